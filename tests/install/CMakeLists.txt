# cmake --install into a temporary prefix, then an external project against it (install_test.sh).
add_test(NAME InstalledPackage.ExternalProjectCertifiesAsTheCli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/consumer)
set_tests_properties(InstalledPackage.ExternalProjectCertifiesAsTheCli PROPERTIES LABELS unit
  ENVIRONMENT "OPENBLAS_NUM_THREADS=1;PYTHONDONTWRITEBYTECODE=1")

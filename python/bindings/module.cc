// The `ecodrive._core` extension: thin pybind11 bindings over the C++ library (the Python
// package `ecodrive` adds the spaces, input checks and docs around it).
#include <pybind11/stl.h>

#include <string>

#include "lib/core/checksum.h"
#include "lib/env/vec_env.h"
#include "python/bindings/bindings.h"

PYBIND11_MODULE(_core, m) {
  m.doc() = "C++ core of the ecodrive Python package (use `import ecodrive`).";
  ecodrive::python::BindConfig(m);
  ecodrive::python::BindVecEnv(m);
  ecodrive::python::BindCertifier(m);
  ecodrive::python::BindControllers(m);
  m.def("certification_status_names", &ecodrive::CertificationStatusNames,
        "Names of the certification statuses in code order (as `ecodrive certify` writes them).");
  m.def(
      "fnv1a64", [](const pybind11::bytes& data, std::uint64_t seed) { return ecodrive::Fnv1a64(std::string(data), seed); },
      pybind11::arg("data"), pybind11::arg("seed") = 14695981039346656037ULL,
      "FNV-1a 64 of `data` continuing from `seed` (lib/core/checksum.h): the checksum of policy weights.");
  m.def("qp_outcome_names", &ecodrive::QpOutcomeNames, "Names of the QP outcomes in code order.");
}

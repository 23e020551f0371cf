// Certifies one state through the installed ecodrive::safety and prints the decision as
// `status u_safe` (u_safe with 12 significant digits, as the CSV of `ecodrive certify`), for tests/install/install_test.sh to compare with
// the installed `ecodrive certify` on the same state.
#include <cstdio>
#include <cstdlib>

#include "lib/safety/tube_mpc.h"

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: certify_one_state X1 X2 U_RL V_C\n");
    return 2;
  }
  const ecodrive::TubeMpc mpc(ecodrive::MpcConfig{}, ecodrive::DynamicsConfig{});
  ecodrive::CertifyRequest request;
  request.x << std::atof(argv[1]), std::atof(argv[2]);
  request.u_rl = std::atof(argv[3]);
  request.v_c = std::atof(argv[4]);
  ecodrive::TubeMpcState state;
  ecodrive::TubeMpcWorkspace workspace;
  const ecodrive::CertifyResult r = mpc.Certify(request, state, workspace);
  std::printf("%s %.12g\n", ecodrive::ToString(r.status).c_str(), r.u_safe);
  return 0;
}

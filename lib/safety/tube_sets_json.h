#pragma once
/// @file The offline tube sets as a JSON document (what `ecodrive sets` writes).

#include <iosfwd>

#include "lib/safety/tube_sets.h"

namespace ecodrive {

/// Writes K, P, ρ(A_K), A_K, Z (vertices, H-rep, s, α, ε), X̄ and Ū bounds, X_f (H-rep and
/// vertices) and the verification results (RPI and invariance violations, DARE residual)
/// as one JSON object. H-reps are {"A": [[a1, a2], …], "b": […]} for {x : A x ≤ b}.
void WriteTubeSetsJson(const TubeSets& sets, double mrpi_epsilon, std::ostream& os);

}  // namespace ecodrive

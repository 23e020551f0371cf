#pragma once
/// @file A deterministic split of recorded events by id (train / validation / test).

#include <vector>

#include "lib/config/bounds.h"

namespace ecodrive {

/// Keeps the ids with id mod `modulus` in `residues`; modulus 0 keeps every id. E.g.
/// modulus 5: residues [0, 1, 2] train, [3] validation, [4] test. It depends on the id
/// only, so the same rule splits any data set with the same layout.
struct IdSplit {
  int modulus = 0;
  std::vector<int> residues;

  bool Keeps(int id) const {
    if (modulus <= 0) return true;
    const int r = ((id % modulus) + modulus) % modulus;
    for (int k : residues)
      if (k == r) return true;
    return false;
  }

  template <class V>
  void Visit(V& v) {
    v.Field("modulus", modulus, NonNegative());
    v.Field("residues", residues, NonNegative());
    v.Check(modulus == 0 || !residues.empty(), "residues", "at least one residue when modulus > 0");
    bool in_range = true;
    for (int r : residues) in_range = in_range && (modulus == 0 || r < modulus);
    v.Check(in_range, "residues", "residues < modulus");
  }
};

}  // namespace ecodrive

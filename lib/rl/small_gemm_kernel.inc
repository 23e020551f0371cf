// The kernel of gemm::Multiply, written once over an instruction set `Isa` and compiled once
// per instruction set by small_gemm.cc (#include inside a `#pragma GCC target` region and a
// namespace of its own). Isa provides: Vec, kLanes, kRows (register-block rows with two
// vectors per row), kRowsOneVector (with one), kLaneBroadcastRows (rows of a one-vector block
// whose A elements are broadcast from a register, 0 for none), Zero, Load, Broadcast (from
// memory), LaneBroadcast (lane q of a register), Fma (a · b + c, one rounding), Add, Max
// (returns its second operand when either is NaN or both are zeros), Store. Finished
// (small_gemm.cc) is the epilogue of one scalar.

/// C(i0 … i0+MR−1, j0 … j0+kLanes·V−1) = A(rows, :) · B(:, cols), kept in registers over all k.
template <int MR, int V>
inline void VectorBlock(int k, const Strided& a, int i0, const float* b, long ldb, int j0, const StridedOut& c,
                        const Epilogue& e) {
  // Fully unrolled, so that the accumulators live in registers (an indexed array would spill).
  typename Isa::Vec acc[MR][V];
#pragma GCC unroll 16
  for (int r = 0; r < MR; ++r) {
#pragma GCC unroll 2
    for (int v = 0; v < V; ++v) acc[r][v] = Isa::Zero();
  }
  int p = 0;
  if constexpr (V == 1 && Isa::kLaneBroadcastRows > 0) {
    // One vector of B per step leaves the loads (MR broadcasts + 1) the bottleneck, not the
    // multiply-adds. With A's rows contiguous, the first rows' elements are loaded a vector of
    // kLanes steps at a time and broadcast lane by lane in registers (a shuffle, not a load).
    // The same products in the same order, so the same bits.
    constexpr int kShuffled = MR < Isa::kLaneBroadcastRows ? MR : Isa::kLaneBroadcastRows;
    if (a.col_stride == 1) {
      for (; p + Isa::kLanes <= k; p += Isa::kLanes) {
        typename Isa::Vec av[kShuffled];
#pragma GCC unroll 16
        for (int r = 0; r < kShuffled; ++r) av[r] = Isa::Load(a.data + (i0 + r) * a.row_stride + p);
#pragma GCC unroll 16
        for (int q = 0; q < Isa::kLanes; ++q) {
          const typename Isa::Vec bv = Isa::Load(b + (p + q) * ldb + j0);
#pragma GCC unroll 16
          for (int r = 0; r < MR; ++r) {
            const typename Isa::Vec ar = r < kShuffled ? Isa::LaneBroadcast(av[r < kShuffled ? r : 0], q)
                                                       : Isa::Broadcast(a.data + (i0 + r) * a.row_stride + p + q);
            acc[r][0] = Isa::Fma(ar, bv, acc[r][0]);
          }
        }
      }
    }
  }
  const float* bp = b + p * ldb + j0;
  const float* ap = a.data + i0 * a.row_stride + p * a.col_stride;
  for (; p < k; ++p, bp += ldb, ap += a.col_stride) {
    typename Isa::Vec bv[V];
#pragma GCC unroll 2
    for (int v = 0; v < V; ++v) bv[v] = Isa::Load(bp + Isa::kLanes * v);
#pragma GCC unroll 16
    for (int r = 0; r < MR; ++r) {
      const typename Isa::Vec ar = Isa::Broadcast(ap + r * a.row_stride);
#pragma GCC unroll 2
      for (int v = 0; v < V; ++v) acc[r][v] = Isa::Fma(ar, bv[v], acc[r][v]);
    }
  }
#pragma GCC unroll 16
  for (int r = 0; r < MR; ++r) {
#pragma GCC unroll 2
    for (int v = 0; v < V; ++v) {
      if (e.bias != nullptr) {
        const float* bias = e.bias_per_row ? e.bias + i0 + r : e.bias + j0 + Isa::kLanes * v;
        acc[r][v] = Isa::Add(acc[r][v], e.bias_per_row ? Isa::Broadcast(bias) : Isa::Load(bias));
      }
      if (e.relu) acc[r][v] = Isa::Max(Isa::Zero(), acc[r][v]);
    }
    if (c.col_stride == 1) {
      float* out = c.data + (i0 + r) * c.row_stride + j0;
#pragma GCC unroll 2
      for (int v = 0; v < V; ++v) Isa::Store(out + Isa::kLanes * v, acc[r][v]);
    }
  }
  if (c.col_stride == 1) return;
  // A transposed result, once per block (k products per element): the block goes through a
  // tile, then out in 8 × 8 register transposes when C's columns are contiguous, else one by one.
  constexpr int kCols = Isa::kLanes * V;
  float tile[MR * kCols];
#pragma GCC unroll 16
  for (int r = 0; r < MR; ++r) {
#pragma GCC unroll 2
    for (int v = 0; v < V; ++v) Isa::Store(tile + r * kCols + Isa::kLanes * v, acc[r][v]);
  }
  float* out = c.data + i0 * c.row_stride + j0 * c.col_stride;
  if (c.row_stride == 1) {
    Transpose(tile, MR, kCols, kCols, out, c.col_stride);
  } else {
    for (int r = 0; r < MR; ++r) {
      for (int j = 0; j < kCols; ++j) out[r * c.row_stride + j * c.col_stride] = tile[r * kCols + j];
    }
  }
}

/// Rows i0 … i0+rows−1 (rows ≤ MR) of a column block, in one register block of that height.
template <int V, int MR>
inline void RowBlock(int rows, int k, const Strided& a, int i0, const float* b, long ldb, int j0,
                     const StridedOut& c, const Epilogue& e) {
  if constexpr (MR > 0) {
    if (rows == MR) {
      VectorBlock<MR, V>(k, a, i0, b, ldb, j0, c, e);
    } else {
      RowBlock<V, MR - 1>(rows, k, a, i0, b, ldb, j0, c, e);
    }
  }
}

/// Columns j0 … j0+kLanes·V−1 of C, in as few row blocks as kRows allows, of balanced heights
/// (the batch of 16 is 8 + 8, not 12 + 4: a short block does few multiply-adds per load).
template <int V>
void VectorColumns(int m, int k, const Strided& a, const float* b, long ldb, int j0, const StridedOut& c,
                   const Epilogue& e) {
  constexpr int kMaxRows = V == 1 ? Isa::kRowsOneVector : Isa::kRows;
  const int blocks = (m + kMaxRows - 1) / kMaxRows;
  for (int block = 0, i = 0; block < blocks; ++block) {
    const int rows = (m - i) / (blocks - block);
    RowBlock<V, kMaxRows>(rows, k, a, i, b, ldb, j0, c, e);
    i += rows;
  }
}

/// Column j of C (one of the last n mod kLanes), eight rows at a time: eight independent chains
/// of fused multiply-adds, in the same order of operations as the vector blocks.
void ScalarColumn(int m, int k, const Strided& a, const float* b, long ldb, int j, const StridedOut& c,
                  const Epilogue& e) {
  constexpr int kChains = 8;
  int i = 0;
  for (; i + kChains <= m; i += kChains) {
    float s[kChains] = {};
    for (int p = 0; p < k; ++p) {
      const float bp = b[p * ldb + j];
#pragma GCC unroll 8
      for (int r = 0; r < kChains; ++r) s[r] = std::fma(a.data[(i + r) * a.row_stride + p * a.col_stride], bp, s[r]);
    }
#pragma GCC unroll 8
    for (int r = 0; r < kChains; ++r) c.data[(i + r) * c.row_stride + j * c.col_stride] = Finished(s[r], e, i + r, j);
  }
  for (; i < m; ++i) {
    float s = 0.0f;
    for (int p = 0; p < k; ++p) s = std::fma(a.data[i * a.row_stride + p * a.col_stride], b[p * ldb + j], s);
    c.data[i * c.row_stride + j * c.col_stride] = Finished(s, e, i, j);
  }
}

void MultiplyKernel(int m, int n, int k, const Strided& a, const float* b, long ldb, const StridedOut& c,
                    const Epilogue& e) {
  int j = 0;
  for (; j + 2 * Isa::kLanes <= n; j += 2 * Isa::kLanes) VectorColumns<2>(m, k, a, b, ldb, j, c, e);
  for (; j + Isa::kLanes <= n; j += Isa::kLanes) VectorColumns<1>(m, k, a, b, ldb, j, c, e);
  for (; j < n; ++j) ScalarColumn(m, k, a, b, ldb, j, c, e);
}

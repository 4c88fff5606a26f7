#include "intentnav/map/tiled_grid.h"

#include <algorithm>
#include <cstring>

namespace intentnav::map {
namespace {

// Floor division by the tile size for negative indices too.
inline int32_t TileOf(int32_t cell) { return cell >> TiledGrid::kTileShift; }
inline int32_t InTile(int32_t cell) { return cell & (TiledGrid::kTileSize - 1); }

template <typename Fn>
void ForEachTileSpan(const CellRect& rect, Fn&& fn) {
  // Calls fn(tile_row, tile_col, local_row0, local_col0, rect_row, rect_col, rows, cols)
  // for each tile-aligned sub-block of rect.
  const int32_t r_end = rect.row0 + rect.rows;
  const int32_t c_end = rect.col0 + rect.cols;
  for (int32_t r = rect.row0; r < r_end;) {
    const int32_t tr = TileOf(r);
    const int32_t r_next = std::min(r_end, (tr + 1) * TiledGrid::kTileSize);
    for (int32_t c = rect.col0; c < c_end;) {
      const int32_t tc = TileOf(c);
      const int32_t c_next = std::min(c_end, (tc + 1) * TiledGrid::kTileSize);
      fn(tr, tc, InTile(r), InTile(c), r - rect.row0, c - rect.col0, r_next - r, c_next - c);
      c = c_next;
    }
    r = r_next;
  }
}

}  // namespace

const TiledGrid::Tile* TiledGrid::Find(int32_t tile_row, int32_t tile_col) const {
  const auto it = tiles_.find(Key(tile_row, tile_col));
  return it == tiles_.end() ? nullptr : it->second.get();
}

TiledGrid::Tile* TiledGrid::FindOrCreate(int32_t tile_row, int32_t tile_col) {
  auto& slot = tiles_[Key(tile_row, tile_col)];
  if (!slot) {
    slot = std::make_unique<Tile>();
    slot->fill(0);
  }
  return slot.get();
}

uint8_t TiledGrid::Get(CellIndex cell) const {
  const Tile* tile = Find(TileOf(cell.row), TileOf(cell.col));
  return tile ? (*tile)[InTile(cell.row) * kTileSize + InTile(cell.col)] : 0;
}

void TiledGrid::Set(CellIndex cell, uint8_t flags) {
  if (flags == 0) return;
  Tile* tile = FindOrCreate(TileOf(cell.row), TileOf(cell.col));
  (*tile)[InTile(cell.row) * kTileSize + InTile(cell.col)] |= flags;
}

void TiledGrid::Unset(CellIndex cell, uint8_t flags) {
  const auto it = tiles_.find(Key(TileOf(cell.row), TileOf(cell.col)));
  if (it == tiles_.end()) return;
  (*it->second)[InTile(cell.row) * kTileSize + InTile(cell.col)] &= static_cast<uint8_t>(~flags);
}

void TiledGrid::Read(const CellRect& rect, uint8_t* dst, std::size_t stride) const {
  ForEachTileSpan(rect, [&](int32_t tr, int32_t tc, int32_t lr, int32_t lc, int32_t rr, int32_t rc,
                            int32_t rows, int32_t cols) {
    const Tile* tile = Find(tr, tc);
    for (int32_t i = 0; i < rows; ++i) {
      uint8_t* out = dst + static_cast<std::size_t>(rr + i) * stride + rc;
      if (tile) {
        std::memcpy(out, tile->data() + (lr + i) * kTileSize + lc, cols);
      } else {
        std::memset(out, 0, cols);
      }
    }
  });
}

void TiledGrid::MergeOr(const CellRect& rect, const uint8_t* src, std::size_t stride) {
  ForEachTileSpan(rect, [&](int32_t tr, int32_t tc, int32_t lr, int32_t lc, int32_t rr, int32_t rc,
                            int32_t rows, int32_t cols) {
    Tile* tile = nullptr;
    for (int32_t i = 0; i < rows; ++i) {
      const uint8_t* in = src + static_cast<std::size_t>(rr + i) * stride + rc;
      if (!tile) {
        // Allocate lazily: a span of zeros must not create a tile.
        bool any = false;
        for (int32_t j = 0; j < cols && !any; ++j) any = in[j] != 0;
        if (!any) continue;
        tile = FindOrCreate(tr, tc);
      }
      uint8_t* out = tile->data() + (lr + i) * kTileSize + lc;
      for (int32_t j = 0; j < cols; ++j) out[j] |= in[j];
    }
  });
}

bool TiledGrid::AllocatedBounds(CellRect* rect) const {
  if (tiles_.empty()) return false;
  int32_t r0 = INT32_MAX, c0 = INT32_MAX, r1 = INT32_MIN, c1 = INT32_MIN;
  for (const auto& [key, tile] : tiles_) {
    const int32_t tr = static_cast<int32_t>(key >> 32);
    const int32_t tc = static_cast<int32_t>(static_cast<uint32_t>(key & 0xffffffffu));
    r0 = std::min(r0, tr);
    r1 = std::max(r1, tr);
    c0 = std::min(c0, tc);
    c1 = std::max(c1, tc);
  }
  *rect = CellRect{r0 * kTileSize, c0 * kTileSize, (r1 - r0 + 1) * kTileSize,
                   (c1 - c0 + 1) * kTileSize};
  return true;
}

}  // namespace intentnav::map

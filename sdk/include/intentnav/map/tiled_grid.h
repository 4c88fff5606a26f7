// Unbounded grid of cell flags stored as fixed-size square tiles allocated on first write.
// Memory grows with the area that holds any flag, never with distance travelled.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <unordered_map>

#include "intentnav/map/grid_geometry.h"

namespace intentnav::map {

class TiledGrid {
 public:
  static constexpr int kTileShift = 6;  // 64 x 64 cells = 3.2 m at 0.05 m
  static constexpr int kTileSize = 1 << kTileShift;
  using Tile = std::array<uint8_t, kTileSize * kTileSize>;

  uint8_t Get(CellIndex cell) const;

  // Copies the flags of `rect` into dst (row-major, `stride` bytes per row); cells in
  // unallocated tiles read as 0.
  void Read(const CellRect& rect, uint8_t* dst, std::size_t stride) const;

  // ORs src into the grid. Tiles are allocated only where src has a non-zero cell.
  void MergeOr(const CellRect& rect, const uint8_t* src, std::size_t stride);

  // ORs `flags` into one cell.
  void Set(CellIndex cell, uint8_t flags);
  // Clears `flags` of one cell (an unallocated tile is already clear and stays unallocated).
  void Unset(CellIndex cell, uint8_t flags);

  // Bounding rectangle of all allocated tiles; false when the grid is empty.
  bool AllocatedBounds(CellRect* rect) const;

  std::size_t tile_count() const { return tiles_.size(); }
  std::size_t memory_bytes() const { return tiles_.size() * sizeof(Tile); }
  void Clear() { tiles_.clear(); }

 private:
  static int64_t Key(int32_t tile_row, int32_t tile_col) {
    // Shift as unsigned: left-shifting a negative int64_t is undefined before C++20.
    return static_cast<int64_t>((static_cast<uint64_t>(static_cast<uint32_t>(tile_row)) << 32) |
                                static_cast<uint32_t>(tile_col));
  }
  const Tile* Find(int32_t tile_row, int32_t tile_col) const;
  Tile* FindOrCreate(int32_t tile_row, int32_t tile_col);

  std::unordered_map<int64_t, std::unique_ptr<Tile>> tiles_;
};

}  // namespace intentnav::map

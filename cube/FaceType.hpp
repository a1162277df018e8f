// Physical boundary face types and the face numbering used everywhere:
// face = 2*axis + side, i.e. x_lo, x_hi, y_lo, y_hi, z_lo, z_hi.
#pragma once

namespace cubefsi {

enum class FaceType { Wall, Slip, Periodic, Inflow, Outflow };
constexpr int kNumFaces = 6;

constexpr int faceAxis(int face) { return face / 2; }
constexpr int faceSide(int face) { return face % 2; } // 0 = low, 1 = high

} // namespace cubefsi

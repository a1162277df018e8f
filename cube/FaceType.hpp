// Physical boundary face types and the face numbering used everywhere:
// face = 2*axis + side, i.e. x_lo, x_hi, y_lo, y_hi, z_lo, z_hi.
#pragma once

#include "core/base/EnumNames.hpp"

namespace cubefsi {

enum class FaceType { Wall, Slip, Periodic, Inflow, Outflow };
inline constexpr EnumName<FaceType> kFaceTypeNames[] = {{FaceType::Wall, "wall"},
                                                        {FaceType::Slip, "slip"},
                                                        {FaceType::Periodic, "periodic"},
                                                        {FaceType::Inflow, "inflow"},
                                                        {FaceType::Outflow, "outflow"}};
constexpr int kNumFaces = 6;

constexpr int faceAxis(int face) {
    return face / 2;
}
constexpr int faceSide(int face) {
    return face % 2;
} // 0 = low, 1 = high

} // namespace cubefsi

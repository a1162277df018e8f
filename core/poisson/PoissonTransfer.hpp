// PoissonTransfer: the grid transfers of the cell-centred multigrid, between a
// level with 2n cells per cube side and the next coarser one with n (the same
// cubes, so both stay inside each cube and never communicate).
//
//   restrictAverage:  coarse = mean of the 2^d fine children (the residual
//                     restriction; interior of `fine` read, interior of
//                     `coarse` written).
//   restrictTransposed: coarse = (1/2^d) P^T fine, P the prolongation below:
//                     weights (1, 3, 3, 1)/8 per direction over the 4^d fine
//                     cells around each coarse cell. Reads the first ghost
//                     layer of `fine`, which must be exchanged and
//                     boundary-filled (the pressure mirror is then exactly the
//                     transpose of the mirrored coarse ghosts used by P).
//   prolongAdd:       fine += bilinear (2D) / trilinear (3D) cell-centred
//                     interpolation of coarse, weights 9/16, 3/16, 3/16, 1/16
//                     in 2D and 27/64, 9/64, 3/64, 1/64 in 3D. Reads the first
//                     ghost layer of `coarse` (faces, edges and corners), which
//                     must be valid: exchanged and boundary-filled, so the
//                     interpolant is even at Neumann and odd (zero on the
//                     face) at Dirichlet faces. Writes the first ghost layer
//                     of `fine` too, by the expression the neighbour cube
//                     uses for its interior: if fine's ghosts held the
//                     neighbours' values before, they hold them after (the
//                     caller then only boundary-fills, no exchange; ghosts
//                     beyond a domain face are garbage until filled).
//
// Local. Fields may have any ghost width >= 1; both must hold the same cubes.
#pragma once

namespace cubefsi {

class Field;

void restrictAverage(const Field& fine, Field& coarse);
void restrictTransposed(const Field& fine, Field& coarse);
void prolongAdd(const Field& coarse, Field& fine);

} // namespace cubefsi

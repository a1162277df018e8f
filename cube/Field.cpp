#include "cube/Field.hpp"

#include <algorithm>

namespace cubefsi {

Field::Field(std::string name, const CubeLayout& layout, int numCubes, int numComponents)
    : m_name(std::move(name)), m_layout(layout), m_numCubes(numCubes),
      m_numComponents(numComponents),
      m_data(layout.blockSize() * static_cast<std::size_t>(numCubes) *
                 static_cast<std::size_t>(numComponents),
             0.0) {}

void Field::fill(Real value) {
    std::fill(m_data.begin(), m_data.end(), value);
}

} // namespace cubefsi

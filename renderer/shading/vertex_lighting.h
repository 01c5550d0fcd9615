#pragma once
// Flat and Gouraud shading in a spectral frame: the lighting model at the
// vertices for one pixel sample, at that sample's wavelengths. The vertex
// cache holds RGB only and a spectral sample's wavelengths are its own, so
// the vertices are lit per sample instead of once per frame: the same model
// and the same vertex points, only uncached.
#include "shading/shade.h"

namespace glanz {

// The model at vertices v[0 … count) of mesh `mesh` (its back side when
// `back` and the mesh is two-sided), at the wavelengths of lane `lane`,
// each clamped as the mesh asks and weighted by w[i]; light j's share into
// shares[j·packet_width + lane] for light_shares lights. Instantiated for
// the spectral channel counts 4, 8 and 16.
template <int N>
Channels<N> light_vertices(const ShadeFrame& frame, int mesh, const unsigned* v, const float* w, int count, bool back,
                           const LaneWavelengths<N>& wavelengths, int lane, Channels<N>* shares, std::size_t light_shares,
                           LightingCounts& counts);

}  // namespace glanz

// The colour map 0 (PLplot) of every figure, the run figures' and the campaign plots', in
// FigureColour's order: white, black, blue, red, green, grey, orange, light blue. The
// colours also differ in grey level (the light blue of the true deck is well apart from
// black).
#pragma once

#include <plplot/plplot.h>

namespace tl {

inline constexpr PLINT kPaletteRed[8] = {255, 0, 31, 214, 44, 150, 230, 120};
inline constexpr PLINT kPaletteGreen[8] = {255, 0, 119, 39, 160, 150, 120, 175};
inline constexpr PLINT kPaletteBlue[8] = {255, 0, 180, 40, 44, 150, 0, 225};

}  // namespace tl

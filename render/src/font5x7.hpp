// A 5 x 7 bitmap font for titles and labels: digits, upper-case letters (lower case is drawn as
// upper case) and the punctuation of numbers and units.
#pragma once

#include <cctype>
#include <string>

namespace vehsim::font {

constexpr int kWidth = 5, kHeight = 7;

/// Seven rows of five columns, '#' set. Null for characters the font lacks (drawn blank).
inline const char* glyph(char c) {
  switch (std::toupper(static_cast<unsigned char>(c))) {
    case '0': return " ### #   ##  ### # ###  ##   # ### ";
    case '1': return "  #   ##    #    #    #    #   ### ";
    case '2': return " ### #   #    #   #   #   #   #####";
    case '3': return "#####   #   #     #     ##   # ### ";
    case '4': return "   #   ##  # # #  # #####   #    # ";
    case '5': return "######    ####     #    ##   # ### ";
    case '6': return "  ##  #   #    #### #   ##   # ### ";
    case '7': return "#####    #   #   #   #    #    #   ";
    case '8': return " ### #   ##   # ### #   ##   # ### ";
    case '9': return " ### #   ##   # ####    #   #  ##  ";
    case 'A': return " ### #   ##   #######   ##   ##   #";
    case 'B': return "#### #   ##   ##### #   ##   ##### ";
    case 'C': return " ### #   ##    #    #    #   # ### ";
    case 'D': return "###  #  # #   ##   ##   ##  # ###  ";
    case 'E': return "######    #    #### #    #    #####";
    case 'F': return "######    #    #### #    #    #    ";
    case 'G': return " ### #   ##    # ####   ##   # ####";
    case 'H': return "#   ##   ##   #######   ##   ##   #";
    case 'I': return " ###   #    #    #    #    #   ### ";
    case 'J': return "  ###   #    #    #    # #  #  ##  ";
    case 'K': return "#   ##  # # #  ##   # #  #  # #   #";
    case 'L': return "#    #    #    #    #    #    #####";
    case 'M': return "#   ### ### # ##   ##   ##   ##   #";
    case 'N': return "#   ##   ###  ## # ##  ###   ##   #";
    case 'O': return " ### #   ##   ##   ##   ##   # ### ";
    case 'P': return "#### #   ##   ##### #    #    #    ";
    case 'Q': return " ### #   ##   ##   ## # ##  #  ## #";
    case 'R': return "#### #   ##   ##### # #  #  # #   #";
    case 'S': return " #####    #     ###     #    ##### ";
    case 'T': return "#####  #    #    #    #    #    #  ";
    case 'U': return "#   ##   ##   ##   ##   ##   # ### ";
    case 'V': return "#   ##   ##   ##   ##   # # #   #  ";
    case 'W': return "#   ##   ##   ## # ## # ## # # # # ";
    case 'X': return "#   ##   # # #   #   # # #   ##   #";
    case 'Y': return "#   ##   # # #   #    #    #    #  ";
    case 'Z': return "#####    #   #   #   #   #    #####";
    case '.': return "                          ##   ##  ";
    case ',': return "                     ##    #   #   ";
    case ':': return "      ##   ##        ##   ##       ";
    case '-': return "               #####               ";
    case '/': return "    #    #   #   #   #   #    #    ";
    case '(': return "   #   #   #    #    #     #     # ";
    case ')': return " #     #     #    #    #   #   #   ";
    case '%': return "##   ##  #   #   #   #   #  ##   ##";
    case '=': return "          #####     #####          ";
    case '+': return "       #    #  #####  #    #       ";
    case '*': return "       #  # # #  ###  # # #  #     ";
    case '#': return " # #  # # ##### # # ##### # #  # # ";
    case '_': return "                              #####";
    default: return nullptr;
  }
}

/// Is pixel (col, row) of the glyph set? Row 0 is the top.
inline bool set(const char* g, int col, int row) {
  if (!g) return false;
  const int k = row * kWidth + col;
  // Rows are stored back to back; a shorter string (trailing blanks dropped) reads as blank.
  for (int i = 0; i <= k; ++i)
    if (g[i] == '\0') return false;
  return g[k] == '#';
}

/// Width of `s` laid out with `px` units per font pixel: each character and a blank column after it.
template <class T>
T text_width(const std::string& s, T px) {
  return static_cast<T>(s.size()) * (kWidth + 1) * px;
}

/// Lays out `s` from its top-left corner (x, y), `px` units per font pixel and a blank column
/// between characters, and calls `pixel(x0, y0)` with the top-left corner of every set pixel.
template <class T, class Pixel>
void for_each_pixel(const std::string& s, T x, T y, T px, Pixel&& pixel) {
  for (char c : s) {
    const char* g = glyph(c);
    for (int row = 0; row < kHeight; ++row)
      for (int col = 0; col < kWidth; ++col)
        if (set(g, col, row)) pixel(x + col * px, y + row * px);
    x += (kWidth + 1) * px;
  }
}

}  // namespace vehsim::font

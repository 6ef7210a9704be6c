#pragma once
// The TOF camera's error model. Every term can be switched off; TofNoise::clean() switches all off
// (geometry and shading stay: a clean frame is the exact rendering, quantized to 1 mm).
//
// Definitions (d = range along the pixel ray in metres, rho = effective return of the pixel:
// reflectance · cos(incidence) · illumination(u, v), rho_ref = reference return):
//   range sigma (mm)      sigma = (sigma_a + sigma_b · d²) · sqrt(rho_ref / max(rho, rho_floor))
//   amplitude bias (mm)   bias  = amplitude_bias_mm · (1 - min(rho, rho_ref) / rho_ref)
//                         (dark print returns late: it looks farther away)
//   wiggling (mm)         wiggle = wiggle_amplitude_mm · sin(2π · range / wiggle_period_mm)
//                         (the harmonics of a not quite sinusoidal modulation)
// the range error sigma·N(0,1) + bias acts along the ray, so z changes by the same relative
// amount; the depth image is then rounded to whole millimetres.
#include <cstdint>

namespace handeye::drivers {

struct TofNoise {
  std::uint64_t seed = 20230117;  // every frame draws from (seed, frame number)

  // Depth (range) noise.
  double sigma_a_mm = 4.0;
  double sigma_b_mm_per_m2 = 5.0;
  double rho_ref = 0.85;    // return of white paper facing the camera
  double rho_floor = 0.02;  // clamps the 1/sqrt(amplitude) growth
  double amplitude_bias_mm = 6.0;
  double wiggle_amplitude_mm = 2.0;
  double wiggle_period_mm = 375.0;  // a quarter of the 1.5 m ambiguity range at 100 MHz

  // Invalid pixels.
  double invalid_probability = 0.002;  // random dropouts
  double min_return = 0.004;  // rho·(0.5 m / d)² below this is too dark to measure -> invalid

  // Mixed ("flying") pixels at depth edges: a pixel whose footprint spans two surfaces more
  // than `flying_pixel_min_jump_mm` apart reports the amplitude-weighted mean range with this
  // probability, is dropped (invalid) with `edge_invalid_probability`, else keeps the near one.
  double flying_pixel_probability = 0.5;
  double edge_invalid_probability = 0.25;
  double flying_pixel_min_jump_mm = 20.0;

  // Gross errors: a pixel jumps by a uniform offset in ±[gross_min_mm, gross_max_mm].
  double gross_error_probability = 0.0;
  double gross_min_mm = 50.0;
  double gross_max_mm = 300.0;

  // Amplitude image (8-bit): intensity = 255 · gain · rho · (0.5 m / d)^falloff_exponent, then
  // noise sigma = amplitude_sigma + amplitude_shot · sqrt(intensity) grey levels.
  double amplitude_sigma = 1.5;
  double amplitude_shot = 0.25;

  // Uneven illumination: vignetting 1 - vignetting · r² (r = distance from the principal point
  // over the half diagonal) and a linear gradient gradient_x · x + gradient_y · y (x, y in
  // [-1, 1] across the image). Both also lower rho, hence raise depth noise at the borders.
  double vignetting = 0.35;
  double gradient_x = 0.10;
  double gradient_y = -0.06;

  // Colour image noise (grey levels per channel).
  double color_sigma = 2.0;

  // No noise, no dropouts, no flying pixels, no vignetting/gradient. Depth still quantized.
  static TofNoise clean() {
    TofNoise n;
    n.sigma_a_mm = 0.0;
    n.sigma_b_mm_per_m2 = 0.0;
    n.amplitude_bias_mm = 0.0;
    n.wiggle_amplitude_mm = 0.0;
    n.invalid_probability = 0.0;
    n.min_return = 0.0;
    n.flying_pixel_probability = 0.0;
    n.edge_invalid_probability = 0.0;
    n.gross_error_probability = 0.0;
    n.amplitude_sigma = 0.0;
    n.amplitude_shot = 0.0;
    n.vignetting = 0.0;
    n.gradient_x = 0.0;
    n.gradient_y = 0.0;
    n.color_sigma = 0.0;
    return n;
  }
};

}  // namespace handeye::drivers

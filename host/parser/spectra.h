// Spectra to RGB for an RGB renderer: named spectra, sampled (wavelength, value) pairs, blackbody emitters.
// Conversion integrates against the CIE 1931 color matching functions, then maps XYZ to the scene's RGB space.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "base/rgb.h"
#include "host/parser/params.h"

namespace lc {

// RGB working spaces of the ColorSpace directive ("srgb", "rec2020", "aces2065-1", "dci-p3").
// Returns false for an unknown name. The parser only validates ColorSpace names; the ParserTarget calls
// setColorSpace, and conversions (getOneRGB, ...) use the space current at the time of the call.
// "dci-p3" uses the D65 white point, as pbrt-v4 does.
bool setColorSpace(const std::string& name);
const std::string& currentColorSpace();
bool isKnownColorSpace(const std::string& name);

// Conversion conventions (an RGB renderer's stand-in for pbrt-v4's spectral pipeline):
// - XYZ = integral of S(lambda) times the CIE 1931 2-degree matching functions over 360..830 nm, divided by the
//   integral of y-bar, so a constant spectrum c has luminance Y = c.
// - Albedo / Unbounded: XYZ is white-balanced from the equal-energy white to the color space's white (Bradford)
//   before the XYZ->RGB matrix, so a constant spectrum c maps to exactly (c, c, c). Albedo results are clamped
//   to [0, 1], all results to >= 0 (out-of-gamut spectra). For optical constants this is the conversion whose
//   per-channel Fresnel reflectance best matches the color of the spectral reflectance (gold: within 0.03 per
//   channel), although gold's eta then has red ~0.08 where per-wavelength tables quote ~0.18 near 650 nm.
// - Illuminant: no white balance (as pbrt-v4's film without white balancing): XYZ->RGB directly, so a D65
//   spectrum is white in srgb and a constant spectrum 1 has luminance 1 (equal-energy white, slightly pink).
// Piecewise-linear spectra are zero outside their first and last wavelength (as pbrt-v4's).

// CIE XYZ to linear RGB of the current color space (no white balance, no clamping).
RGB xyzToRGB(float x, float y, float z);

// Piecewise-linear spectrum given as (lambda nm, value) pairs sorted by wavelength, to RGB.
RGB sampledSpectrumToRGB(const std::vector<float>& lambdaValuePairs, SpectrumType type);
// Named spectra as pbrt-v4 knows them ("metal-Au-eta", "metal-Au-k", "metal-Ag-eta", ..., "glass-BK7",
// "stdillum-D65", ...); nullopt for an unknown name.
std::optional<RGB> namedSpectrumToRGB(const std::string& name, SpectrumType type);
// Blackbody emitter at kelvin, normalized as pbrt-v4 does (peak 1), to RGB as an Illuminant.
RGB blackbodyToRGB(float kelvin);
// Blackbody emitter at kelvin scaled to luminance 1 (what a pbrt-v4 light ends up emitting for "blackbody L",
// since lights divide by the spectrum's photometric value); used by getOneRGB for SpectrumType::Illuminant.
RGB blackbodyToRGBUnitLuminance(float kelvin);
// Planck's law: spectral radiance of a blackbody at lambda nm, in W / (m^2 sr m); 0 for kelvin <= 0.
float planck(float lambdaNm, float kelvin);
// Reads a .spd file: whitespace-separated wavelength/value pairs, '#' comments. Throws SceneError at loc.
std::vector<float> readSpdFile(const std::string& path, const FileLoc& loc);
// A named spectrum that stands for the index of refraction of a transparent material ("glass-BK7", and the
// crystals "metal-MgO-eta", "metal-TiO2-eta") as a single eta at 550 nm; nullopt for others (metals included).
std::optional<float> namedSpectrumEta(const std::string& name);

// True for the names namedSpectrumToRGB knows.
bool isNamedSpectrum(const std::string& name);
// A named spectrum as (lambda nm, value) pairs; illuminants ("stdillum-*", "illum-acesD60") are scaled to
// luminance 1 as pbrt-v4 does. nullopt for an unknown name.
std::optional<std::vector<float>> namedSpectrumSamples(const std::string& name);
// CIE daylight illuminant of correlated colour temperature cct (clamped to the formula's 4000..25000 K) as
// (lambda nm, value) pairs at 10 nm from 300 to 830 nm, relative (100 at 560 nm): CIE 15:2004 section 3.1, the
// chromaticity on the daylight locus, then S0 + M1 S1 + M2 S2 with M1, M2 rounded to three decimals (which gives
// back the tabulated D65 at 6500 * 1.4388 / 1.4380 K).
std::vector<float> cieDaylightSpectrum(float cct);
// All names namedSpectrumToRGB knows, for error messages and documentation.
std::vector<std::string> namedSpectrumNames();
// Value of piecewise-linear (lambda, value) pairs at lambda; 0 outside their range.
float evalSampledSpectrum(const std::vector<float>& lambdaValuePairs, float lambda);
// CIE 1931 2-degree color matching functions at lambda nm (multi-lobe Gaussian fit of Wyman, Sloan & Shirley
// 2013, "Simple Analytic Approximations to the CIE XYZ Color Matching Functions", JCGT 2(2)).
float cieX(float lambda);
float cieY(float lambda);
float cieZ(float lambda);

}  // namespace lc

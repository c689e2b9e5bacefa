// keeler/core/constants.hpp — units and physical constants, with their sources.
//
// keeler works in astronomical units (au), Julian years (yr = 365.25 d) and
// solar masses (Msun). Angles are radians everywhere. This is the only header
// that holds physical constants; every other file takes them from here.
//
// Each constant comes in the style of <numbers>: `name_v<T>` for any scalar
// type T and `name` for double. Derived constants are computed from the SI
// values below at compile time, so the derivation is the documentation.
//
// Sources
//  [IAU2012]  IAU 2012 Resolution B2: au = 149 597 870 700 m exactly.
//  [IAU2015]  IAU 2015 Resolution B3: nominal solar and planetary values,
//             L_sun = 3.828e26 W, GM_J = 1.2668653e17 m^3 s^-2,
//             GM_sun(nominal) = 1.3271244e20 m^3 s^-2.
//  [DE430]    Folkner et al. (2014), IPN Progress Report 42-196: the
//             TDB-compatible GM_sun = 1.32712440041e20 m^3 s^-2.
//  [SI]       c = 299 792 458 m/s exactly (SI definition).
//  [CODATA18] G = 6.67430e-11 m^3 kg^-1 s^-2 (CODATA 2018), used only to turn
//             a mass density in kg m^-3 into keeler units.
//
// A note on G: the project's design fixes G = 39.476926421 au^3 Msun^-1 yr^-2.
// That value is GM_sun [DE430] expressed in au and Julian years; the IAU 2015
// nominal GM_sun (1.3271244e20, exactly, 3.1e-10 smaller) would give
// 39.476926409. The difference is far below any physical effect in keeler; we
// keep the design's value and derive it from [DE430] so the digits are checked.
#pragma once

#include <keeler/core/config.hpp>

#include <numbers>

KEELER_NAMESPACE_BEGIN
namespace constants {

// ---- SI definitions (the inputs) -------------------------------------------
/// Astronomical unit in metres [IAU2012], exact.
template <class T>
inline constexpr T au_in_m_v = T(149597870700.0L);
/// Second per day, exact.
template <class T>
inline constexpr T day_in_s_v = T(86400.0L);
/// Days per Julian year, exact.
template <class T>
inline constexpr T year_in_days_v = T(365.25L);
/// Julian year in seconds, exact.
template <class T>
inline constexpr T year_in_s_v = T(365.25L * 86400.0L);
/// GM of the Sun in m^3 s^-2 [DE430] (see the note on G above).
template <class T>
inline constexpr T gm_sun_si_v = T(1.32712440041e20L);
/// GM of Jupiter in m^3 s^-2, nominal [IAU2015].
template <class T>
inline constexpr T gm_jupiter_si_v = T(1.2668653e17L);
/// Nominal GM of the Sun in m^3 s^-2 [IAU2015], exact; used for mass ratios.
template <class T>
inline constexpr T gm_sun_nominal_si_v = T(1.3271244e20L);
/// Speed of light in m/s [SI], exact.
template <class T>
inline constexpr T c_si_v = T(299792458.0L);
/// Nominal solar luminosity in W [IAU2015].
template <class T>
inline constexpr T l_sun_si_v = T(3.828e26L);
/// Newtonian constant of gravitation in m^3 kg^-1 s^-2 [CODATA18].
template <class T>
inline constexpr T g_si_v = T(6.67430e-11L);

// ---- keeler units: au, yr, Msun ---------------------------------------------
/// Gravitational constant in au^3 Msun^-1 yr^-2 (= GM_sun; 39.476926421).
template <class T>
inline constexpr T G_v = T(1.32712440041e20L * (365.25L * 86400.0L) * (365.25L * 86400.0L) /
                           (149597870700.0L * 149597870700.0L * 149597870700.0L));
/// Speed of light in au/yr (63241.0771).
template <class T>
inline constexpr T c_v = T(299792458.0L * (365.25L * 86400.0L) / 149597870700.0L);
/// Jupiter's mass in Msun, GM_J / GM_sun with nominal values [IAU2015]
/// (1/1047.5655).
template <class T>
inline constexpr T jupiter_mass_v = T(1.2668653e17L / 1.3271244e20L);
/// One day in years.
template <class T>
inline constexpr T day_v = T(1.0L / 365.25L);
/// Solar mass in kg, GM_sun [DE430] / G [CODATA18].
template <class T>
inline constexpr T sun_mass_in_kg_v = T(1.32712440041e20L / 6.67430e-11L);
/// Solar luminosity in Msun au^2 yr^-3 (W = kg m^2 s^-3).
template <class T>
inline constexpr T l_sun_v = T(3.828e26L / (1.32712440041e20L / 6.67430e-11L) * (365.25L * 86400.0L) *
                               (365.25L * 86400.0L) * (365.25L * 86400.0L) / (149597870700.0L * 149597870700.0L));
/// One degree in radians (for converting user input; keeler itself uses radians).
template <class T>
inline constexpr T degree_v = std::numbers::pi_v<T> / T(180);

inline constexpr double au_in_m = au_in_m_v<double>;
inline constexpr double day_in_s = day_in_s_v<double>;
inline constexpr double year_in_days = year_in_days_v<double>;
inline constexpr double year_in_s = year_in_s_v<double>;
inline constexpr double gm_sun_si = gm_sun_si_v<double>;
inline constexpr double gm_jupiter_si = gm_jupiter_si_v<double>;
inline constexpr double gm_sun_nominal_si = gm_sun_nominal_si_v<double>;
inline constexpr double c_si = c_si_v<double>;
inline constexpr double l_sun_si = l_sun_si_v<double>;
inline constexpr double g_si = g_si_v<double>;
inline constexpr double G = G_v<double>;
inline constexpr double c = c_v<double>;
inline constexpr double jupiter_mass = jupiter_mass_v<double>;
inline constexpr double day = day_v<double>;
inline constexpr double sun_mass_in_kg = sun_mass_in_kg_v<double>;
inline constexpr double l_sun = l_sun_v<double>;
inline constexpr double degree = degree_v<double>;

}  // namespace constants
KEELER_NAMESPACE_END

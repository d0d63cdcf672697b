//! The WGS84 ellipsoid: radii of curvature for the geodetic position
//! equations and the normal gravity (NIMA TR8350.2, 3rd ed., §4).

/// Semi-major axis a [m].
pub const A: f64 = 6_378_137.0;
/// Flattening f.
pub const F: f64 = 1.0 / 298.257_223_563;
/// First eccentricity squared e² = f(2 − f).
pub const E2: f64 = F * (2.0 - F);
/// Normal gravity at the equator γ_e [m/s²].
pub const GAMMA_E: f64 = 9.780_325_335_9;
/// Somigliana's constant k = (b·γ_p)/(a·γ_e) − 1.
pub const K: f64 = 0.001_931_852_652_41;
/// m = ω²a²b/GM.
pub const M: f64 = 0.003_449_786_506_84;

/// Meridian radius of curvature M(φ) and prime-vertical radius N(φ) [m].
#[inline]
pub fn radii(latitude: f64) -> (f64, f64) {
    let s = latitude.sin();
    let w2 = 1.0 - E2 * s * s;
    let w = w2.sqrt();
    (A * (1.0 - E2) / (w2 * w), A / w)
}

/// Normal gravity at geodetic latitude φ and height h above the ellipsoid
/// [m/s²]: Somigliana's closed formula on the ellipsoid,
/// `γ = γ_e (1 + k sin²φ)/sqrt(1 − e² sin²φ)`, with the second-order height
/// correction `γ_h = γ [1 − 2/a (1 + f + m − 2f sin²φ) h + 3h²/a²]`
/// (TR8350.2 eqs. 4-1 and 4-3).
#[inline]
pub fn normal_gravity(latitude: f64, h: f64) -> f64 {
    let s2 = latitude.sin().powi(2);
    let g0 = GAMMA_E * (1.0 + K * s2) / (1.0 - E2 * s2).sqrt();
    g0 * (1.0 - 2.0 / A * (1.0 + F + M - 2.0 * F * s2) * h + 3.0 * h * h / (A * A))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_gravity_matches_tr8350_values() {
        // TR8350.2 Table 3.4/3.5: γ_e = 9.7803253359, γ_p = 9.8321849378 m/s².
        assert!((normal_gravity(0.0, 0.0) - 9.780_325_335_9).abs() < 1e-10);
        let gp = normal_gravity(std::f64::consts::FRAC_PI_2, 0.0);
        assert!((gp - 9.832_184_937_8).abs() < 1e-9, "{gp}");
        // Free-air gradient ≈ −3.086e-6 s⁻² at mid latitudes.
        let l = 45f64.to_radians();
        let grad = (normal_gravity(l, 1000.0) - normal_gravity(l, 0.0)) / 1000.0;
        assert!((grad + 3.086e-6).abs() < 0.005e-6, "{grad}");
    }

    #[test]
    fn radii_of_curvature_at_equator_and_pole() {
        let (m, n) = radii(0.0);
        assert!((n - A).abs() < 1e-6 && (m - A * (1.0 - E2)).abs() < 1e-6);
        let (m, n) = radii(std::f64::consts::FRAC_PI_2);
        // At the pole both equal a²/b.
        let b = A * (1.0 - F);
        assert!((m - A * A / b).abs() < 1e-4 && (n - A * A / b).abs() < 1e-4);
    }
}

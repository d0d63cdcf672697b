//! The unit library: SI units with their base-unit exponents and the display
//! units that masters offer for them. A model names units; the
//! `UnitDefinitions` of its modelDescription are derived from this table.

use model_description::{BaseUnit, DisplayUnit, Unit};

/// `(name, [kg, m, s, A, K, mol, cd, rad])`.
const SI: &[(&str, [i32; 8])] = &[
    ("s", [0, 0, 1, 0, 0, 0, 0, 0]),
    ("m", [0, 1, 0, 0, 0, 0, 0, 0]),
    ("m2", [0, 2, 0, 0, 0, 0, 0, 0]),
    ("kg", [1, 0, 0, 0, 0, 0, 0, 0]),
    ("K", [0, 0, 0, 0, 1, 0, 0, 0]),
    ("rad", [0, 0, 0, 0, 0, 0, 0, 1]),
    ("1/rad", [0, 0, 0, 0, 0, 0, 0, -1]),
    ("rad/s", [0, 0, -1, 0, 0, 0, 0, 1]),
    ("m/s", [0, 1, -1, 0, 0, 0, 0, 0]),
    ("m/s2", [0, 1, -2, 0, 0, 0, 0, 0]),
    ("N", [1, 1, -2, 0, 0, 0, 0, 0]),
    ("Pa", [1, -1, -2, 0, 0, 0, 0, 0]),
    ("Pa.s", [1, -1, -1, 0, 0, 0, 0, 0]),
    ("kg/s", [1, 0, -1, 0, 0, 0, 0, 0]),
    ("kg/m3", [1, -3, 0, 0, 0, 0, 0, 0]),
    ("W", [1, 2, -3, 0, 0, 0, 0, 0]),
    ("J", [1, 2, -2, 0, 0, 0, 0, 0]),
    ("kg/J", [0, -2, 2, 0, 0, 0, 0, 0]),
    ("V", [1, 2, -3, -1, 0, 0, 0, 0]),
    ("A", [0, 0, 0, 1, 0, 0, 0, 0]),
    ("Ohm", [1, 2, -3, -2, 0, 0, 0, 0]),
    ("W/m2", [1, 0, -3, 0, 0, 0, 0, 0]),
    ("N.m", [1, 2, -2, 0, 0, 0, 0, 0]),
    ("N.m/A", [1, 2, -2, -1, 0, 0, 0, 0]),
    ("N.m.s/rad", [1, 2, -1, 0, 0, 0, 0, -1]),
    ("C", [0, 0, 1, 1, 0, 0, 0, 0]),
    ("kg.m2", [1, 2, 0, 0, 0, 0, 0, 0]),
    ("m2/s2", [0, 2, -2, 0, 0, 0, 0, 0]),
    ("1/s", [0, 0, -1, 0, 0, 0, 0, 0]),
    ("rad/s2", [0, 0, -2, 0, 0, 0, 0, 1]),
];

/// Units that are a multiple of an SI unit: `(name, exponents, factor)`,
/// value in SI = factor · value (FMI's `BaseUnit factor`). For parameters
/// that users state in that unit by convention (a UTC hour of day).
const SCALED: &[(&str, [i32; 8], f64)] = &[("h", [0, 0, 1, 0, 0, 0, 0, 0], 3600.0)];

/// `(unit, display unit, factor, offset)`: display = factor · value + offset.
const DISPLAY: &[(&str, &str, f64, f64)] = &[
    ("rad", "deg", 180.0 / std::f64::consts::PI, 0.0),
    ("rad/s", "deg/s", 180.0 / std::f64::consts::PI, 0.0),
    ("1/rad", "1/deg", std::f64::consts::PI / 180.0, 0.0),
    ("m", "ft", 1.0 / 0.3048, 0.0),
    ("m", "km", 1e-3, 0.0),
    ("m", "NM", 1.0 / 1852.0, 0.0),
    ("m/s", "kt", 3600.0 / 1852.0, 0.0),
    ("m/s", "km/h", 3.6, 0.0),
    ("m/s", "ft/min", 60.0 / 0.3048, 0.0),
    ("K", "degC", 1.0, -273.15),
    ("Pa", "hPa", 1e-2, 0.0),
    ("kg/s", "kg/h", 3600.0, 0.0),
    ("N", "kN", 1e-3, 0.0),
    ("W", "kW", 1e-3, 0.0),
    ("s", "min", 1.0 / 60.0, 0.0),
    ("s", "h", 1.0 / 3600.0, 0.0),
    ("C", "A.h", 1.0 / 3600.0, 0.0),
    ("J", "W.h", 1.0 / 3600.0, 0.0),
    ("J", "kW.h", 1.0 / 3.6e6, 0.0),
];

/// The definition of `name` with the display units listed in `display`
/// (only those actually used, in table order), or `None` if unknown.
pub fn unit_definition(name: &str, display: &[&str]) -> Option<Unit> {
    let (e, factor) = match SI.iter().find(|(n, _)| *n == name) {
        Some((_, e)) => (e, 1.0),
        None => SCALED
            .iter()
            .find(|(n, _, _)| *n == name)
            .map(|(_, e, f)| (e, *f))?,
    };
    Some(Unit {
        name: name.to_string(),
        base_unit: Some(BaseUnit {
            kg: e[0],
            m: e[1],
            s: e[2],
            a: e[3],
            k: e[4],
            mol: e[5],
            cd: e[6],
            rad: e[7],
            factor,
            offset: 0.0,
        }),
        display_units: DISPLAY
            .iter()
            .filter(|(u, d, _, _)| *u == name && display.contains(d))
            .map(|(_, d, factor, offset)| DisplayUnit {
                name: d.to_string(),
                factor: *factor,
                offset: *offset,
            })
            .collect(),
    })
}

/// Whether `display` is a known display unit of `unit`.
pub fn is_display_unit_of(unit: &str, display: &str) -> bool {
    DISPLAY
        .iter()
        .any(|(u, d, _, _)| *u == unit && *d == display)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_display_unit_belongs_to_a_known_unit() {
        for (u, d, f, _) in DISPLAY {
            assert!(unit_definition(u, &[d]).is_some(), "{u} unknown");
            assert!(f.is_finite() && *f != 0.0);
        }
    }

    #[test]
    fn conversions_match_their_definitions() {
        // 1 kt = 1852 m / 3600 s; 1 ft = 0.3048 m exactly (international definitions).
        let kt = DISPLAY.iter().find(|r| r.1 == "kt").unwrap();
        assert!((kt.2 * 1852.0 / 3600.0 - 1.0).abs() < 1e-15);
        let ft = DISPLAY.iter().find(|r| r.1 == "ft").unwrap();
        assert!((ft.2 * 0.3048 - 1.0).abs() < 1e-15);
        let n = unit_definition("N", &[]).unwrap().base_unit.unwrap();
        assert_eq!((n.kg, n.m, n.s), (1, 1, -2));
        assert!(unit_definition("furlong", &[]).is_none());
        // An hour is 3600 s: BaseUnit s=1 with factor 3600.
        let h = unit_definition("h", &[]).unwrap().base_unit.unwrap();
        assert_eq!((h.s, h.factor), (1, 3600.0));
        let ah = DISPLAY.iter().find(|r| r.1 == "A.h").unwrap();
        assert!((ah.2 * 3600.0 - 1.0).abs() < 1e-15);
        assert_eq!(
            unit_definition("m", &["ft"]).unwrap().display_units.len(),
            1
        );
    }
}

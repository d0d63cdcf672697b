//! The FMU parameters of one fuselage side's energy system, declared once
//! for every FMU that contains it (ElhaspaEnergy, ElhaspaFlight), so that
//! their names, units and descriptions cannot drift apart.

use crate::battery::BatteryTables;
use crate::Side;
use environment::solar::AirmassModel;
use environment::sun::Epoch;
use fmu_core::{declare_each as each, declare_each2 as each2, Declarer};

/// What every assumed datum's description says.
pub const ASSUMED: &str = "assumption: ELHASPA's energy-system data are not public";

/// A model that holds the energy-system data of the right-hand side (the
/// left side is its mirror image).
pub trait HasEnergySystem {
    /// The right-hand side's data.
    fn energy_side(&mut self) -> &mut Side;
}

/// A model that also holds the UTC start, the airmass choice and the two
/// batteries' initial states of charge (both ELHASPA FMUs).
pub trait HasSolarSetting: HasEnergySystem {
    /// UTC date and hour at simulation time 0.
    fn epoch(&mut self) -> &mut Epoch;
    /// `airmassModel` ([`AIRMASS_KASTEN_YOUNG`] or [`AIRMASS_YOUNG_1994`]).
    fn airmass_model(&mut self) -> &mut i32;
    /// `stateOfCharge0[1..2]`.
    fn initial_soc(&mut self) -> &mut [f64; 2];
}

/// `airmassModel` enumeration: Kasten–Young 1989 on the apparent zenith.
pub const AIRMASS_KASTEN_YOUNG: i32 = 1;
/// `airmassModel` enumeration: Young 1994 on the true zenith.
pub const AIRMASS_YOUNG_1994: i32 = 2;

/// The airmass formula of an `airmassModel` value.
pub fn airmass(model: i32) -> AirmassModel {
    if model == AIRMASS_YOUNG_1994 {
        AirmassModel::Young1994
    } else {
        AirmassModel::KastenYoung1989
    }
}

/// Declares `startYear`, `startMonth`, `startDay`, `startHourUTC`.
pub fn declare_epoch<M: HasSolarSetting>(d: &mut Declarer<M>) {
    d.integer("startYear", |m| &mut m.epoch().year)
        .parameter()
        .min(1901.0)
        .max(2099.0)
        .describe("UTC calendar year at simulation time 0");
    d.integer("startMonth", |m| &mut m.epoch().month)
        .parameter()
        .min(1.0)
        .max(12.0)
        .describe("UTC calendar month at simulation time 0");
    d.integer("startDay", |m| &mut m.epoch().day)
        .parameter()
        .min(1.0)
        .max(31.0)
        .describe("UTC day of the month at simulation time 0 (checked against the month)");
    d.real("startHourUTC", |m| &mut m.epoch().hour_utc)
        .parameter()
        .unit("h")
        .min(0.0)
        .max(24.0)
        .describe("UTC hour of day at simulation time 0");
}

/// Declares the `airmassModel` enumeration parameter.
pub fn declare_airmass_model<M: HasSolarSetting>(d: &mut Declarer<M>) {
    let airmass = d.enumeration_type(
        "AirmassModel",
        "Relative airmass formula",
        &[
            (
                "kastenYoung1989",
                "Kasten-Young 1989 on the apparent zenith angle",
            ),
            ("young1994", "Young 1994 on the true zenith angle"),
        ],
    );
    d.enumeration("airmassModel", airmass, |m| m.airmass_model())
        .parameter()
        .describe("Relative airmass formula for the atmospheric extinction");
}

/// Declares `stateOfCharge0[1..2]`.
pub fn declare_initial_soc<M: HasSolarSetting>(d: &mut Declarer<M>) {
    each!(
        d.real,
        "stateOfCharge0[{}]",
        [0, 1],
        |m| m.initial_soc()[K],
        |b, n| b
            .parameter()
            .min(0.0)
            .max(1.0)
            .describe(&format!("Initial state of charge of battery {n}"))
    );
}

/// Checks the UTC start, the initial states of charge and the energy system
/// of `m`, naming the parameters; returns the battery tables.
pub fn check_setting<M: HasSolarSetting>(m: &mut M) -> Result<BatteryTables, String> {
    let e = *m.epoch();
    e.check().map_err(|err| {
        format!(
            "parameters startYear, startMonth, startDay, startHourUTC = {}, {}, {}, {}: {err}",
            e.year, e.month, e.day, e.hour_utc
        )
    })?;
    for (k, s) in m.initial_soc().iter().enumerate() {
        if !(0.0..=1.0).contains(s) {
            return Err(format!(
                "parameter stateOfCharge0[{}] = {s} must be within [0, 1]",
                k + 1
            ));
        }
    }
    m.energy_side().check()
}

/// The name of panel `n` (1-based) of the default layout.
pub fn panel_name(n: usize) -> &'static str {
    ["centre wing", "inner wing", "outer wing"][n - 1]
}

fn axis(n: usize) -> &'static str {
    ["x (forward)", "y (right)", "z (down)"][n - 1]
}

/// Declares the solar generator, battery, manager, motor and load parameters.
pub fn declare_parameters<M: HasEnergySystem>(d: &mut Declarer<M>) {
    d.real("cellShortCircuitCurrent", |m| {
        &mut m.energy_side().cell.short_circuit_current
    })
    .parameter()
    .unit("A")
    .min(0.0)
    .describe(&format!(
        "Short-circuit current of one cell at 1000 W/m2 (156 mm mono-Si); {ASSUMED}"
    ));
    d.real("cellOpenCircuitVoltage", |m| {
        &mut m.energy_side().cell.open_circuit_voltage
    })
    .parameter()
    .unit("V")
    .min(0.0)
    .describe(&format!(
        "Open-circuit voltage of one cell at 1000 W/m2; {ASSUMED}"
    ));
    d.real("cellIdealityFactor", |m| &mut m.energy_side().cell.ideality)
        .parameter()
        .min(0.0)
        .describe(&format!("Diode ideality factor n of the cells; {ASSUMED}"));
    d.real("cellTemperature", |m| &mut m.energy_side().cell.temperature)
        .parameter()
        .unit("K")
        .display_unit("degC")
        .min(0.0)
        .describe(&format!(
            "Cell temperature (thermal voltage n k T / q); {ASSUMED}"
        ));
    d.real("cellArea", |m| &mut m.energy_side().cell.area)
        .parameter()
        .unit("m2")
        .min(0.0)
        .describe(&format!(
            "Area of one cell (for the solar area figure); {ASSUMED}"
        ));
    d.real("mpptEfficiency", |m| &mut m.energy_side().mppt_efficiency)
        .parameter()
        .min(0.0)
        .max(1.0)
        .describe(&format!(
            "Efficiency of the maximum power point trackers (bus power / panel power); {ASSUMED}"
        ));
    each!(
        d.integer,
        "panel[{}].cellsInSeries",
        [0, 1, 2],
        |m| m.energy_side().panels[K].series,
        |b, n| b.parameter().min(1.0).describe(&format!(
            "Cells in series per string of panel {n} ({}); {ASSUMED}",
            panel_name(n)
        ))
    );
    each!(
        d.integer,
        "panel[{}].parallelStrings",
        [0, 1, 2],
        |m| m.energy_side().panels[K].strings,
        |b, n| b.parameter().min(1.0).describe(&format!(
            "Parallel strings of panel {n} ({}); {ASSUMED}",
            panel_name(n)
        ))
    );
    each2!(
        d.real,
        "panel[{}].normal[{}]",
        [
            (0, 0),
            (0, 1),
            (0, 2),
            (1, 0),
            (1, 1),
            (1, 2),
            (2, 0),
            (2, 1),
            (2, 2)
        ],
        |m| m.energy_side().panels[I].normal[J],
        |b, p, c| {
            b
            .parameter()
            .describe(&format!("Outward normal of panel {p} ({}) on the right-hand side, body {} component (normalised by the model; the left panel is mirrored, y -> -y); {ASSUMED}", panel_name(p), axis(c)))
        }
    );
    each2!(
        d.real,
        "panel[{}].position[{}]",
        [
            (0, 0),
            (0, 1),
            (0, 2),
            (1, 0),
            (1, 1),
            (1, 2),
            (2, 0),
            (2, 1),
            (2, 2)
        ],
        |m| m.energy_side().panels[I].position[J],
        |b, p, c| {
            b
            .parameter()
            .unit("m")
            .describe(&format!("Centre of panel {p} ({}) on the right-hand side, body {} coordinate: the structural point it is fixed to (no shading in the direct-irradiance model); {ASSUMED}", panel_name(p), axis(c)))
        }
    );

    // Parameters: battery and manager
    d.integer("batterySeriesCells", |m| {
        &mut m.energy_side().battery.series
    })
    .parameter()
    .min(1.0)
    .describe(&format!(
        "Li-ion cells in series per pack (12: 44.4 V nominal); {ASSUMED}"
    ));
    d.real("batteryCapacity", |m| &mut m.energy_side().battery.capacity)
        .parameter()
        .unit("C")
        .display_unit("A.h")
        .min(0.0)
        .describe(&format!(
            "Capacity of each pack, 60 A h (2.66 kWh, about 15 kg at 180 Wh/kg); {ASSUMED}"
        ));
    each!(
        d.real,
        "batteryCellVoltage[{}]",
        [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10],
        |m| m.energy_side().battery.cell_ocv[K],
        |b, n| {
            b
            .parameter()
            .unit("V")
            .min(0.0)
            .describe(&format!("Open-circuit voltage of one cell at state of charge {:.1} (Li-ion NMC curve, C1 monotone interpolation); {ASSUMED}", crate::battery::OCV_SOC[n - 1]))
        }
    );
    each2!(
        d.real,
        "batteryResistance[{},{}]",
        [
            (0, 0),
            (0, 1),
            (0, 2),
            (1, 0),
            (1, 1),
            (1, 2),
            (2, 0),
            (2, 1),
            (2, 2),
            (3, 0),
            (3, 1),
            (3, 2),
            (4, 0),
            (4, 1),
            (4, 2)
        ],
        |m| m.energy_side().battery.resistance[I][J],
        |b, i, j| {
            b
            .parameter()
            .unit("Ohm")
            .min(0.0)
            .describe(&format!("Inner resistance of each pack at state of charge {} and current {} C (positive discharging; C1 bicubic interpolation); {ASSUMED}",
                crate::battery::RESISTANCE_SOC[i - 1], crate::battery::RESISTANCE_C_RATE[j - 1]))
        }
    );
    d.real("harnessResistance", |m| {
        &mut m.energy_side().battery.harness_resistance
    })
    .parameter()
    .unit("Ohm")
    .min(0.0)
    .describe(&format!(
        "Resistance of the harness from battery to bus; {ASSUMED}"
    ));
    d.real("maxChargePower", |m| &mut m.energy_side().manager.max_charge_power)
            .parameter()
            .unit("W")
            .min(0.0)
            .describe(&format!("Battery manager: largest power each battery may take while charging (about 0.5 C); {ASSUMED}"));
    d.real("chargeTaperStart", |m| &mut m.energy_side().manager.taper_start)
            .parameter()
            .min(0.0)
            .max(1.0)
            .describe(&format!("Battery manager: state of charge from which the allowed charge power falls (C-infinity) to exactly 0 at full; {ASSUMED}"));
    d.real("managerSharpness", |m| &mut m.energy_side().manager.sharpness)
            .parameter()
            .min(2.0)
            .max(200.0)
            .describe("Battery manager: exponent k of the smooth minimum a b / (a^k + b^k)^(1/k) of available and admissible solar power (20: 3.4 % below the hard minimum at the knee)");

    // Parameters: motor and loads
    d.real("motorTorqueConstant", |m| {
        &mut m.energy_side().motor.torque_constant
    })
    .parameter()
    .unit("N.m/A")
    .min(0.0)
    .describe(&format!(
        "Motor torque and EMF constant k (2 kW direct drive); {ASSUMED}"
    ));
    d.real("motorResistance", |m| &mut m.energy_side().motor.resistance)
        .parameter()
        .unit("Ohm")
        .min(0.0)
        .describe(&format!("Motor winding (copper) resistance; {ASSUMED}"));
    d.real("motorFrictionTorque", |m| {
        &mut m.energy_side().motor.friction_torque
    })
    .parameter()
    .unit("N.m")
    .min(0.0)
    .describe(&format!(
        "Speed-independent friction torque (iron losses); {ASSUMED}"
    ));
    d.real("motorFrictionViscous", |m| {
        &mut m.energy_side().motor.friction_viscous
    })
    .parameter()
    .unit("N.m.s/rad")
    .min(0.0)
    .describe(&format!(
        "Friction torque per shaft speed (iron losses); {ASSUMED}"
    ));
    d.real("motorFrictionSpeedWidth", |m| {
        &mut m.energy_side().motor.friction_speed_width
    })
    .parameter()
    .unit("rad/s")
    .min(0.0)
    .describe("Shaft speed over which the friction torque changes sign (smooth)");
    d.real("motorMaxTorque", |m| &mut m.energy_side().motor.max_torque)
        .parameter()
        .unit("N.m")
        .min(0.0)
        .describe(&format!(
            "Largest electromagnetic torque (2.5 kW at 100 rad/s); {ASSUMED}"
        ));
    d.real("motorTorqueLimitWidth", |m| {
        &mut m.energy_side().motor.torque_limit_width
    })
    .parameter()
    .unit("N.m")
    .min(0.0)
    .describe("Width of the smooth torque limit");
    d.real("loadVoltage", |m| &mut m.energy_side().loads.voltage)
        .parameter()
        .unit("V")
        .min(0.0)
        .describe(&format!(
            "Low-voltage supply of the technical loads; {ASSUMED}"
        ));
    d.real("loadResistance", |m| &mut m.energy_side().loads.resistance)
            .parameter()
            .unit("Ohm")
            .min(0.0)
            .describe(&format!("Resistance of each side's technical loads (avionics, servos, datalink; 30 W at 12 V); {ASSUMED}"));
    d.real("converterEfficiency", |m| {
        &mut m.energy_side().loads.efficiency
    })
    .parameter()
    .min(0.0)
    .max(1.0)
    .describe(&format!(
        "Efficiency of the technical loads' voltage converter; {ASSUMED}"
    ));
    d.real("converterFixedLoss", |m| {
        &mut m.energy_side().loads.fixed_loss
    })
    .parameter()
    .unit("W")
    .min(0.0)
    .describe(&format!(
        "Fixed losses of the technical loads' voltage converter; {ASSUMED}"
    ));
}

//! The interface GUID: a SHA-256 fingerprint of what the binary and the XML
//! must agree on, formatted as an RFC 9562 UUIDv8.
//!
//! Hashed, in order, each field as tag + value with 64-bit big-endian length
//! prefixes (so no two different descriptions serialize to the same bytes):
//! fmiVersion, modelName, the CoSimulation modelIdentifier, the number of
//! variables, then every ScalarVariable with all its attributes and the
//! attributes of its type element. Reals are hashed in their XML spelling.
//! Not hashed: the `guid` field itself, the model's description, author,
//! dates and anything else that does not change the binary interface.

use sha2::{Digest, Sha256};

use crate::format_real;
use crate::types::*;

/// The GUID of `md`'s interface: `{xxxxxxxx-xxxx-8xxx-yxxx-xxxxxxxxxxxx}`,
/// lowercase hex of the first 16 bytes of the SHA-256 of the canonical
/// serialization, with the UUIDv8 version and variant bits set.
pub fn interface_guid(md: &ModelDescription) -> String {
    let mut h = Canon(Sha256::new());
    h.field("fmiVersion", Some(&md.fmi_version));
    h.field("modelName", Some(&md.model_name));
    h.field(
        "modelIdentifier",
        md.co_simulation
            .as_ref()
            .map(|cs| cs.model_identifier.as_str()),
    );
    h.field("variables", Some(&md.model_variables.len().to_string()));
    for v in &md.model_variables {
        h.field("name", Some(&v.name));
        h.field("valueReference", Some(&v.value_reference.to_string()));
        h.field("description", v.description.as_deref());
        h.field("causality", Some(v.causality.as_str()));
        h.field("variability", Some(v.variability.as_str()));
        h.field("initial", v.initial.map(Initial::as_str));
        h.opt_bool(
            "canHandleMultipleSetPerTimeInstant",
            v.can_handle_multiple_set_per_time_instant,
        );
        h.field("type", Some(v.type_name()));
        match &v.kind {
            VariableKind::Real(r) => {
                h.field("declaredType", r.declared_type.as_deref());
                h.field("quantity", r.quantity.as_deref());
                h.field("unit", r.unit.as_deref());
                h.field("displayUnit", r.display_unit.as_deref());
                h.opt_bool("relativeQuantity", r.relative_quantity);
                h.real("min", r.min);
                h.real("max", r.max);
                h.real("nominal", r.nominal);
                h.opt_bool("unbounded", r.unbounded);
                h.real("start", r.start);
                h.display("derivative", r.derivative);
                h.opt_bool("reinit", Some(r.reinit));
            }
            VariableKind::Integer(i) => {
                h.field("declaredType", i.declared_type.as_deref());
                h.field("quantity", i.quantity.as_deref());
                h.display("min", i.min);
                h.display("max", i.max);
                h.display("start", i.start);
            }
            VariableKind::Boolean(b) => {
                h.field("declaredType", b.declared_type.as_deref());
                h.opt_bool("start", b.start);
            }
            VariableKind::String(s) => {
                h.field("declaredType", s.declared_type.as_deref());
                h.field("start", s.start.as_deref());
            }
            VariableKind::Enumeration(e) => {
                h.field("declaredType", Some(&e.declared_type));
                h.field("quantity", e.quantity.as_deref());
                h.display("min", e.min);
                h.display("max", e.max);
                h.display("start", e.start);
            }
        }
    }
    let digest = h.0.finalize();
    let mut b = [0u8; 16];
    b.copy_from_slice(&digest[..16]);
    b[6] = (b[6] & 0x0f) | 0x80; // version 8
    b[8] = (b[8] & 0x3f) | 0x80; // variant 10xx
    let hex: String = b.iter().map(|x| format!("{x:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

/// Length-prefixed, tagged fields; an absent value is distinguished from an
/// empty one by a presence byte.
struct Canon(Sha256);

impl Canon {
    fn bytes(&mut self, b: &[u8]) {
        self.0.update((b.len() as u64).to_be_bytes());
        self.0.update(b);
    }

    fn field(&mut self, tag: &str, value: Option<&str>) {
        self.bytes(tag.as_bytes());
        match value {
            None => self.0.update([0u8]),
            Some(v) => {
                self.0.update([1u8]);
                self.bytes(v.as_bytes());
            }
        }
    }

    fn display<T: ToString>(&mut self, tag: &str, value: Option<T>) {
        self.field(tag, value.map(|v| v.to_string()).as_deref());
    }

    fn real(&mut self, tag: &str, value: Option<f64>) {
        self.field(tag, value.map(format_real).as_deref());
    }

    fn opt_bool(&mut self, tag: &str, value: Option<bool>) {
        self.field(tag, value.map(|b| if b { "true" } else { "false" }));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn md() -> ModelDescription {
        let real = |name: &str, vr: u32, c: Causality, start: Option<f64>| ScalarVariable {
            name: name.into(),
            value_reference: vr,
            description: Some("a variable".into()),
            causality: c,
            variability: if c == Causality::Parameter {
                Variability::Fixed
            } else {
                Variability::Continuous
            },
            initial: None,
            can_handle_multiple_set_per_time_instant: None,
            kind: VariableKind::Real(RealVariable {
                unit: Some("m".into()),
                start,
                ..Default::default()
            }),
        };
        ModelDescription {
            fmi_version: "2.0".into(),
            model_name: "M".into(),
            description: Some("the model".into()),
            co_simulation: Some(CoSimulation {
                model_identifier: "M".into(),
                ..Default::default()
            }),
            model_variables: vec![
                real("p", 1, Causality::Parameter, Some(2.0)),
                real("y", 2, Causality::Output, None),
            ],
            ..Default::default()
        }
    }

    #[test]
    fn format_is_uuid_v8() {
        let g = interface_guid(&md());
        assert_eq!(g.len(), 38);
        let bytes = g.as_bytes();
        assert_eq!((bytes[0], bytes[37]), (b'{', b'}'));
        for pos in [9, 14, 19, 24] {
            assert_eq!(bytes[pos], b'-', "{g}");
        }
        assert_eq!(bytes[15], b'8', "version nibble in {g}");
        assert!(b"89ab".contains(&bytes[20]), "variant in {g}");
        assert!(
            g[1..37]
                .chars()
                .all(|c| c == '-' || c.is_ascii_digit() || ('a'..='f').contains(&c)),
            "{g}"
        );
    }

    #[test]
    fn stable_and_sensitive_to_the_interface() {
        let base = md();
        let g = interface_guid(&base);
        assert_eq!(g, interface_guid(&base.clone()));

        let mut m = base.clone();
        m.guid = "{something-else}".into();
        m.description = Some("another description".into());
        m.author = Some("someone".into());
        m.generation_date_and_time = Some("2024-01-01T00:00:00Z".into());
        assert_eq!(
            interface_guid(&m),
            g,
            "model description/guid/author/date must not matter"
        );

        type Change = Box<dyn Fn(&mut ModelDescription)>;
        let changes: Vec<(&str, Change)> = vec![
            ("name", Box::new(|m| m.model_variables[1].name = "z".into())),
            ("vr", Box::new(|m| m.model_variables[1].value_reference = 3)),
            (
                "causality",
                Box::new(|m| m.model_variables[1].causality = Causality::Local),
            ),
            (
                "variable description",
                Box::new(|m| m.model_variables[1].description = None),
            ),
            (
                "unit",
                Box::new(|m| {
                    if let VariableKind::Real(r) = &mut m.model_variables[1].kind {
                        r.unit = Some("s".into());
                    }
                }),
            ),
            (
                "start",
                Box::new(|m| {
                    if let VariableKind::Real(r) = &mut m.model_variables[0].kind {
                        r.start = Some(2.5);
                    }
                }),
            ),
            ("model name", Box::new(|m| m.model_name = "N".into())),
            (
                "model identifier",
                Box::new(|m| m.co_simulation.as_mut().unwrap().model_identifier = "N".into()),
            ),
            ("order", Box::new(|m| m.model_variables.swap(0, 1))),
        ];
        for (what, change) in changes {
            let mut m = base.clone();
            change(&mut m);
            assert_ne!(
                interface_guid(&m),
                g,
                "changing the {what} must change the GUID"
            );
        }
    }

    #[test]
    fn absent_and_empty_differ() {
        let mut a = md();
        a.model_variables[1].description = None;
        let mut b = md();
        b.model_variables[1].description = Some(String::new());
        assert_ne!(interface_guid(&a), interface_guid(&b));
    }
}

//! An FMU on disk: extracted (if it is a `.fmu` archive), its
//! modelDescription read with `model_description::from_xml`, and the
//! variables in the form the master needs.

use model_description::{
    default_initial, Causality, Initial, ModelDescription, Variability, VariableKind,
};
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ty {
    Real,
    Integer,
    Boolean,
    String,
}

impl Ty {
    pub const ALL: [Ty; 4] = [Ty::Real, Ty::Integer, Ty::Boolean, Ty::String];
}

#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

#[derive(Debug, Clone)]
pub struct Var {
    pub name: String,
    pub vr: u32,
    pub ty: Ty,
    pub causality: Causality,
    pub variability: Variability,
    /// Declared `initial`, or the default of the causality/variability pair.
    pub initial: Option<Initial>,
    pub start: Option<Value>,
    pub min: Option<f64>,
    pub max: Option<f64>,
}

pub struct Fmu {
    pub dir: PathBuf,
    temp: bool,
    pub md: ModelDescription,
    pub lib_path: String,
    pub resource_uri: String,
    pub vars: Vec<Var>,
}

static TEMP_COUNTER: std::sync::atomic::AtomicU32 = std::sync::atomic::AtomicU32::new(0);

fn extract(path: &Path) -> Result<PathBuf, String> {
    let n = TEMP_COUNTER.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("native-master-{}-{n}", std::process::id()));
    let f = std::fs::File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut zip = zip::ZipArchive::new(f).map_err(|e| format!("{}: {e}", path.display()))?;
    for i in 0..zip.len() {
        let mut entry = zip.by_index(i).map_err(|e| e.to_string())?;
        let Some(rel) = entry.enclosed_name() else {
            return Err(format!(
                "{}: unsafe entry name {:?}",
                path.display(),
                entry.name()
            ));
        };
        let out = dir.join(rel);
        if entry.is_dir() {
            std::fs::create_dir_all(&out).map_err(|e| e.to_string())?;
            continue;
        }
        if let Some(p) = out.parent() {
            std::fs::create_dir_all(p).map_err(|e| e.to_string())?;
        }
        let mut w = std::fs::File::create(&out).map_err(|e| e.to_string())?;
        std::io::copy(&mut entry, &mut w).map_err(|e| e.to_string())?;
    }
    Ok(dir)
}

/// `file:///...` URI of a directory, percent-encoding what is not unreserved.
pub fn file_uri(p: &Path) -> String {
    let mut s = String::from("file://");
    for b in p.to_string_lossy().bytes() {
        if b.is_ascii_alphanumeric() || b"/-._~".contains(&b) {
            s.push(b as char);
        } else {
            s.push_str(&format!("%{b:02X}"));
        }
    }
    s
}

impl Fmu {
    pub fn open(path: &Path) -> Result<Fmu, String> {
        let (dir, temp) = if path.is_dir() {
            (path.to_path_buf(), false)
        } else {
            (extract(path)?, true)
        };
        let dir = dir.canonicalize().map_err(|e| e.to_string())?;
        let xml_path = dir.join("modelDescription.xml");
        let xml = std::fs::read_to_string(&xml_path)
            .map_err(|e| format!("{}: {e}", xml_path.display()))?;
        let md = model_description::from_xml(&xml)
            .map_err(|e| format!("{}: {e:?}", xml_path.display()))?;
        let cs = md
            .co_simulation
            .as_ref()
            .ok_or_else(|| format!("{}: no CoSimulation element", path.display()))?;
        let identifier = cs.model_identifier.clone();
        let lib = dir
            .join("binaries")
            .join("linux64")
            .join(format!("{identifier}.so"));
        if !lib.is_file() {
            return Err(format!("{} not found", lib.display()));
        }
        let vars = md
            .model_variables
            .iter()
            .map(|v| {
                let (ty, start, min, max) = match &v.kind {
                    VariableKind::Real(r) => (Ty::Real, r.start.map(Value::Real), r.min, r.max),
                    VariableKind::Integer(i) => (
                        Ty::Integer,
                        i.start.map(Value::Integer),
                        i.min.map(f64::from),
                        i.max.map(f64::from),
                    ),
                    VariableKind::Enumeration(e) => (
                        Ty::Integer,
                        e.start.map(Value::Integer),
                        e.min.map(f64::from),
                        e.max.map(f64::from),
                    ),
                    VariableKind::Boolean(b) => {
                        (Ty::Boolean, b.start.map(Value::Boolean), None, None)
                    }
                    VariableKind::String(s) => {
                        (Ty::String, s.start.clone().map(Value::String), None, None)
                    }
                };
                Var {
                    name: v.name.clone(),
                    vr: v.value_reference,
                    ty,
                    causality: v.causality,
                    variability: v.variability,
                    initial: v
                        .initial
                        .or_else(|| default_initial(v.causality, v.variability)),
                    start,
                    min,
                    max,
                }
            })
            .collect();
        Ok(Fmu {
            resource_uri: file_uri(&dir.join("resources")),
            lib_path: lib.to_string_lossy().into_owned(),
            dir,
            temp,
            md,
            vars,
        })
    }

    pub fn vars_of(&self, ty: Ty) -> impl Iterator<Item = &Var> {
        self.vars.iter().filter(move |v| v.ty == ty)
    }

    /// A value reference that no variable of type `ty` has.
    pub fn unknown_vr(&self, ty: Ty) -> u32 {
        let mut vr = 1_000_000;
        while self.vars_of(ty).any(|v| v.vr == vr) {
            vr += 1;
        }
        vr
    }

    pub fn default_start_time(&self) -> f64 {
        self.md
            .default_experiment
            .as_ref()
            .and_then(|d| d.start_time)
            .unwrap_or(0.0)
    }

    /// A communication step: the DefaultExperiment's stepSize, at most 0.01 s.
    pub fn step_size(&self) -> f64 {
        let h = self
            .md
            .default_experiment
            .as_ref()
            .and_then(|d| d.step_size)
            .unwrap_or(0.01);
        if h > 0.0 && h <= 0.01 {
            h
        } else {
            0.01
        }
    }

    pub fn categories(&self) -> Vec<String> {
        self.md
            .log_categories
            .iter()
            .map(|c| c.name.clone())
            .collect()
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        if self.temp {
            let _ = std::fs::remove_dir_all(&self.dir);
        }
    }
}

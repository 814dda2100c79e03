//! A small strict argument parser: every flag known, every value checked, and
//! each problem a one-line error naming the flag.
use std::collections::BTreeMap;

pub struct Args {
    values: BTreeMap<String, String>,
    flags: Vec<String>,
}

pub type Fail = String;

impl Args {
    /// `valued`: flags that take a value; `switches`: flags that do not.
    pub fn parse(raw: &[String], valued: &[&str], switches: &[&str]) -> Result<Args, Fail> {
        let mut values = BTreeMap::new();
        let mut flags = Vec::new();
        let mut i = 0;
        while i < raw.len() {
            let a = &raw[i];
            let (name, inline) = match a.split_once('=') {
                Some((n, v)) if n.starts_with("--") => (n.to_string(), Some(v.to_string())),
                _ => (a.clone(), None),
            };
            if valued.contains(&name.as_str()) {
                let v = match inline {
                    Some(v) => v,
                    None => {
                        i += 1;
                        raw.get(i)
                            .cloned()
                            .ok_or_else(|| format!("{name}: needs a value"))?
                    }
                };
                if values.insert(name.clone(), v).is_some() {
                    return Err(format!("{name}: given twice"));
                }
            } else if switches.contains(&name.as_str()) {
                flags.push(name);
            } else if name.starts_with('-') {
                return Err(format!("{name}: unknown option"));
            } else {
                return Err(format!("{name}: unexpected argument"));
            }
            i += 1;
        }
        Ok(Args { values, flags })
    }

    pub fn has(&self, flag: &str) -> bool {
        self.flags.iter().any(|f| f == flag)
    }

    pub fn get(&self, name: &str) -> Option<&str> {
        self.values.get(name).map(|s| s.as_str())
    }

    pub fn required(&self, name: &str) -> Result<&str, Fail> {
        self.get(name).ok_or_else(|| format!("{name}: required"))
    }

    pub fn u64_or(&self, name: &str, default: u64) -> Result<u64, Fail> {
        match self.get(name) {
            None => Ok(default),
            Some(v) => v
                .parse::<u64>()
                .map_err(|_| format!("{name}: {v:?} is not a whole number >= 0")),
        }
    }

    pub fn u32_in(&self, name: &str, default: u32, lo: u32, hi: u32) -> Result<u32, Fail> {
        let v = self.u64_or(name, default as u64)?;
        if v < lo as u64 || v > hi as u64 {
            return Err(format!("{name}: {v} is out of range [{lo}, {hi}]"));
        }
        Ok(v as u32)
    }

    pub fn f32_in(&self, name: &str, default: f32, lo: f32, hi: f32) -> Result<f32, Fail> {
        match self.get(name) {
            None => Ok(default),
            Some(v) => parse_f32(name, v, lo, hi),
        }
    }

    pub fn vec3(&self, name: &str, default: [f32; 3], lo: f32, hi: f32) -> Result<[f32; 3], Fail> {
        let Some(v) = self.get(name) else {
            return Ok(default);
        };
        let parts: Vec<&str> = v.split(',').collect();
        if parts.len() != 3 {
            return Err(format!("{name}: {v:?} is not three numbers X,Y,Z"));
        }
        let mut out = [0.0; 3];
        for (k, p) in parts.iter().enumerate() {
            out[k] = parse_f32(name, p.trim(), lo, hi)?;
        }
        Ok(out)
    }
}

pub fn parse_f32(name: &str, v: &str, lo: f32, hi: f32) -> Result<f32, Fail> {
    let x: f32 = v
        .parse()
        .map_err(|_| format!("{name}: {v:?} is not a number"))?;
    if !x.is_finite() {
        return Err(format!("{name}: {v} is not finite"));
    }
    if x < lo || x > hi {
        return Err(format!("{name}: {x} is out of range [{lo}, {hi}]"));
    }
    Ok(x)
}

/// Reads a settings file (`evolve --settings`, `train --settings`): JSON of the
/// command's settings, missing fields taking the paper's values. Returns the
/// settings and the names of the fields the file gave. Errors name the file and
/// the field, in one line.
pub fn settings_file<T: serde::de::DeserializeOwned>(path: &str) -> Result<(T, Vec<String>), Fail> {
    let text = crate::files::read_text_file(std::path::Path::new(path))
        .map_err(|e| format!("{path}: {e}"))?;
    let settings: T = sim_core::error::parse_json(&text).map_err(|e| format!("{path}: {e}"))?;
    let given = match serde_json::from_str::<serde_json::Value>(&text) {
        Ok(serde_json::Value::Object(m)) => m.keys().cloned().collect(),
        _ => Vec::new(),
    };
    Ok((settings, given))
}

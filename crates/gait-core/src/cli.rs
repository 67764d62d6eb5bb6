//! The command line shared by gait examples:
//! `[--nodes N] [--transcription trapezoidal|hermite-simpson]
//! [--step-length L] [--speed V] [--json] [--print-level P] [--out DIR]` plus the
//! model's own switches and numeric options, and the one-line JSON record
//! `{"model","status","objective","step_time_s","step_length_m",
//! "iterations","nodes","transcription","solve_seconds"}`.

use crate::metrics::GaitSolution;
use ocp_core::TranscriptionKind;
use std::collections::BTreeMap;

/// Parsed arguments.
#[derive(Clone, Debug, PartialEq)]
pub struct GaitArgs {
    /// Mesh intervals per phase.
    pub nodes: usize,
    /// Transcription.
    pub transcription: TranscriptionKind,
    /// `--step-length` \[m\], if given.
    pub step_length: Option<f64>,
    /// `--speed` \[m/s\], if given.
    pub speed: Option<f64>,
    /// Print only the JSON line.
    pub json: bool,
    /// nlp-ipm print level.
    pub print_level: u8,
    /// `--out DIR`: write the output files there.
    pub out: Option<std::path::PathBuf>,
    /// The model's switches that were given (`--passive` → "passive").
    pub switches: Vec<String>,
    /// The model's numeric options that were given (`--slope-deg 3` →
    /// "slope-deg" ↦ 3).
    pub values: BTreeMap<String, f64>,
}

impl GaitArgs {
    /// True if switch `name` was given.
    pub fn switch(&self, name: &str) -> bool {
        self.switches.iter().any(|s| s == name)
    }
    /// The numeric option `name`, or `default`.
    pub fn value(&self, name: &str, default: f64) -> f64 {
        self.values.get(name).copied().unwrap_or(default)
    }
}

/// Parse `args` (without the program name). `switches` and `values` are
/// the model's own option names without the leading `--`. Errors name the
/// argument and the bad value.
pub fn parse_args(
    args: &[String],
    default_nodes: usize,
    switches: &[&str],
    values: &[&str],
) -> Result<GaitArgs, String> {
    let mut a = GaitArgs {
        nodes: default_nodes,
        transcription: TranscriptionKind::HermiteSimpson,
        step_length: None,
        speed: None,
        json: false,
        print_level: 0,
        out: None,
        switches: vec![],
        values: BTreeMap::new(),
    };
    let mut it = args.iter();
    let number = |name: &str, v: Option<&String>| -> Result<f64, String> {
        let v = v.ok_or_else(|| format!("{name} needs a value"))?;
        v.parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| format!("{name} {v}: expected a finite number"))
    };
    while let Some(s) = it.next() {
        match s.as_str() {
            "--nodes" => {
                let v = it.next().ok_or("--nodes needs a value")?;
                a.nodes = v
                    .parse()
                    .ok()
                    .filter(|&n: &usize| n > 0)
                    .ok_or_else(|| format!("--nodes {v}: expected a positive integer"))?;
            }
            "--transcription" => {
                let v = it.next().ok_or("--transcription needs a value")?;
                a.transcription = TranscriptionKind::parse(v).ok_or_else(|| {
                    format!("--transcription {v}: expected trapezoidal or hermite-simpson")
                })?;
            }
            "--step-length" => a.step_length = Some(number(s, it.next())?),
            "--speed" => a.speed = Some(number(s, it.next())?),
            "--json" => a.json = true,
            "--out" => a.out = Some(it.next().ok_or("--out needs a directory")?.into()),
            "--print-level" => {
                let v = it.next().ok_or("--print-level needs a value")?;
                a.print_level = v
                    .parse()
                    .map_err(|_| format!("--print-level {v}: expected 0..12"))?;
            }
            other => {
                let name = other.trim_start_matches("--");
                if other.starts_with("--") && switches.contains(&name) {
                    a.switches.push(name.to_string());
                } else if other.starts_with("--") && values.contains(&name) {
                    let v = number(other, it.next())?;
                    a.values.insert(name.to_string(), v);
                } else {
                    return Err(format!("unknown argument {other}"));
                }
            }
        }
    }
    Ok(a)
}

/// Remove a model's string option `--flag VALUE` from `args` (before
/// [`parse_args`]) and return its value, `default` when absent. The value
/// must be one of `choices`; errors name the flag and the bad value.
pub fn take_choice(
    args: &mut Vec<String>,
    flag: &str,
    choices: &[&str],
    default: &str,
) -> Result<String, String> {
    let opt = format!("--{flag}");
    let Some(i) = args.iter().position(|a| *a == opt) else {
        return Ok(default.to_string());
    };
    if i + 1 >= args.len() {
        return Err(format!("{opt} needs a value ({})", choices.join("|")));
    }
    let v = args.remove(i + 1);
    args.remove(i);
    if !choices.contains(&v.as_str()) {
        return Err(format!("{opt} {v}: expected {}", choices.join(" or ")));
    }
    if args.contains(&opt) {
        return Err(format!("{opt} given twice"));
    }
    Ok(v)
}

/// The one-line JSON record of a solved gait.
pub fn json_line(model: &str, s: &GaitSolution, a: &GaitArgs) -> String {
    let num = |v: f64| {
        if v.is_finite() {
            format!("{v}")
        } else {
            "null".into()
        }
    };
    format!(
        "{{\"model\":\"{model}\",\"status\":\"{:?}\",\"objective\":{},\"step_time_s\":{},\
         \"step_length_m\":{},\"iterations\":{},\"nodes\":{},\"transcription\":\"{}\",\
         \"solve_seconds\":{}}}",
        s.solution.status,
        num(s.solution.objective),
        num(s.metrics.step_time),
        num(s.metrics.step_length),
        s.solution.iterations,
        a.nodes,
        a.transcription.name(),
        num(s.solution.solve_seconds)
    )
}

/// A readable summary of a solved gait.
pub fn summary(s: &GaitSolution) -> String {
    let m = &s.metrics;
    let mut o = format!(
        "status {:?} after {} iterations ({:.3} s), objective {:.10}\n\
         step length {:.9} m, step time {:.9} s, speed {:.6} m/s\n",
        s.solution.status,
        s.solution.iterations,
        s.solution.solve_seconds,
        s.solution.objective,
        m.step_length,
        m.step_time,
        m.speed
    );
    for (i, p) in s.solution.phases.iter().enumerate() {
        o += &format!("phase {i} '{}' start state {:?}\n", p.name, p.states[0]);
    }
    for (i, st) in m.strikes.iter().enumerate() {
        o += &format!(
            "strike {i}: step ({:.6}, {:.6}) m, impulse ({:.4}, {:.4}) N s, loss {:.6} J, \
             release velocity {:.4} m/s\n",
            st.step[0],
            st.step[1],
            st.impulse[0],
            st.impulse[1],
            st.energy_loss,
            st.release_velocity
        );
    }
    o += &format!(
        "cycle energy balance residual {:.3e} J ({:.2e} relative)\n",
        m.cycle_energy_residual, m.cycle_energy_residual_relative
    );
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn parses_generic_and_model_options() {
        let a = parse_args(
            &args(&["--passive", "--slope-deg", "4", "--nodes", "20", "--json"]),
            40,
            &["passive"],
            &["slope-deg"],
        )
        .unwrap();
        assert!(a.switch("passive") && a.json);
        assert_eq!(a.value("slope-deg", 3.0), 4.0);
        assert_eq!(a.nodes, 20);
        let e = parse_args(&args(&["--nodes", "0"]), 40, &[], &[]).unwrap_err();
        assert!(e.contains("--nodes 0"));
        let e = parse_args(&args(&["--speed", "fast"]), 40, &[], &[]).unwrap_err();
        assert!(e.contains("--speed fast"));
        assert!(parse_args(&args(&["--bogus"]), 40, &[], &[]).is_err());
    }

    #[test]
    fn takes_a_string_choice() {
        let mut a = args(&["--nodes", "20", "--statement", "isb21"]);
        let v = take_choice(&mut a, "statement", &["kelly", "isb21"], "kelly").unwrap();
        assert_eq!((v.as_str(), a.len()), ("isb21", 2));
        let v = take_choice(&mut a, "statement", &["kelly", "isb21"], "kelly").unwrap();
        assert_eq!(v, "kelly");
        let mut b = args(&["--statement", "paper"]);
        let e = take_choice(&mut b, "statement", &["kelly", "isb21"], "kelly").unwrap_err();
        assert!(e.contains("--statement paper"));
        let mut c = args(&["--statement"]);
        assert!(take_choice(&mut c, "statement", &["kelly"], "kelly").is_err());
    }
}

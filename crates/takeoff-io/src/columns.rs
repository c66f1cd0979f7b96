//! A column mapping: which columns of a lab's file hold the time, the fore-aft and the
//! vertical force, in which units and with which sign ([`ColumnMap`]).
//!
//! Written as `KEY=COLUMN`, items separated by commas:
//!
//! ```text
//! time=Time:frame,fx=Fx,fy=Fy        frames at --rate Hz, forces in N
//! time=t_ms:ms,fx=-Fy,fy=Fz:kN        time in ms, fore-aft axis backwards, forces in kN
//! fx=Fx*0.5,fy=Fz*0.5                 no time column (give the rate), a gain of 0.5
//! ```
//!
//! * Keys: `time` (optional: without it, sample *i* is at *i* / rate), `fx` (fore-aft, +
//!   in the running direction) and `fy` (vertical, + up), both required.
//! * `COLUMN` is a header name, matched without regard to case or surrounding spaces.
//! * Time units after `:`: `s` (the default), `ms`, or `frame` (frame numbers counted from
//!   1, as Vicon, Qualisys and the Fukuchi files write them: frame *n* is at
//!   (*n* − 1) / rate, so the rate must be given).
//! * Force units after `:`: `N` (the default), `kN` (× 1000), `daN` (× 10), `lbf`
//!   (× 4.448 221 615 260 5); and/or a factor `*NUMBER` before the unit (`fy=Fz*1000`);
//!   a leading `-` flips the sign (`fx=-Fx`, for a lab whose fore-aft axis points backwards,
//!   or `fy=-Fz` for the force on the plate instead of the force on the athlete).
//!
//! The mapping is kept in the [`crate::ReadOptions`] of a result, as the text above
//! ([`ColumnMap`] serialises to and from that string), so a report reads the file the same
//! way.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

/// The unit of a mapped time column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TimeUnit {
    /// Seconds.
    Seconds,
    /// Milliseconds.
    Milliseconds,
    /// Frame numbers counted from 1 at a given rate: frame n at (n − 1) / rate.
    Frame,
}

impl TimeUnit {
    fn suffix(self) -> &'static str {
        match self {
            TimeUnit::Seconds => "s",
            TimeUnit::Milliseconds => "ms",
            TimeUnit::Frame => "frame",
        }
    }
}

/// The column that holds the time, and its unit.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeColumn {
    /// The header name, as written in the mapping.
    pub name: String,
    /// Its unit.
    pub unit: TimeUnit,
}

/// A force unit that can follow `:` in a mapping, with its factor to newtons.
const FORCE_UNITS: [(&str, f64); 4] = [
    ("N", 1.0),
    ("kN", 1000.0),
    ("daN", 10.0),
    ("lbf", 4.448_221_615_260_5),
];

/// The column that holds one force component, and how to turn it into newtons on the athlete.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceColumn {
    /// The header name, as written in the mapping.
    pub name: String,
    /// `-` before the name: the sign is flipped.
    pub negate: bool,
    /// The factor after `*` (1 if none).
    pub factor: f64,
    /// The unit after `:` (`N` if none), one of `N`, `kN`, `daN`, `lbf`.
    pub unit: &'static str,
}

impl ForceColumn {
    /// The factor from a cell to newtons: sign × factor × unit.
    pub fn scale(&self) -> f64 {
        let unit = FORCE_UNITS
            .iter()
            .find(|(u, _)| *u == self.unit)
            .map_or(1.0, |(_, f)| *f);
        let sign = if self.negate { -1.0 } else { 1.0 };
        sign * self.factor * unit
    }

    /// A column read as it is: newtons, no sign flip.
    pub fn plain(name: &str) -> ForceColumn {
        ForceColumn {
            name: name.to_string(),
            negate: false,
            factor: 1.0,
            unit: "N",
        }
    }
}

/// Which columns of a file hold the time and the two forces (the [module docs](self) give
/// the syntax).
///
/// ```
/// use takeoff_io::ColumnMap;
/// let map: ColumnMap = "time=Time:frame, fx=-Fx, fy=Fz:kN".parse().unwrap();
/// assert_eq!(map.fy.scale(), 1000.0);
/// assert_eq!(map.fx.scale(), -1.0);
/// assert_eq!(map.to_string(), "time=Time:frame,fx=-Fx,fy=Fz:kN");
/// let err = "fx=Fx".parse::<ColumnMap>().unwrap_err();
/// assert_eq!(err.to_string(), "fy is missing; name the vertical force column too, e.g. fx=Fx,fy=Fz");
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub struct ColumnMap {
    /// The time column; `None`: sample i is at i / rate.
    pub time: Option<TimeColumn>,
    /// The fore-aft force, + in the running direction.
    pub fx: ForceColumn,
    /// The vertical force, + up (on the athlete).
    pub fy: ForceColumn,
}

/// A column mapping that cannot be understood: what is wrong and how to write it.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{problem}; {fix}")]
pub struct ColumnMapError {
    /// What is wrong.
    pub problem: String,
    /// How to write it.
    pub fix: String,
}

fn bad(problem: impl Into<String>, fix: impl Into<String>) -> ColumnMapError {
    ColumnMapError {
        problem: problem.into(),
        fix: fix.into(),
    }
}

impl FromStr for ColumnMap {
    type Err = ColumnMapError;

    fn from_str(s: &str) -> Result<ColumnMap, ColumnMapError> {
        let mut time = None;
        let mut fx = None;
        let mut fy = None;
        for item in s.split(',').map(str::trim).filter(|i| !i.is_empty()) {
            let Some((key, value)) = item.split_once('=') else {
                return Err(bad(
                    format!("{item:?} has no '='"),
                    "write each item as KEY=COLUMN, e.g. time=Time,fx=Fx,fy=Fz",
                ));
            };
            let key = key.trim().to_ascii_lowercase();
            let value = value.trim();
            let slot_taken = match key.as_str() {
                "time" => time.is_some(),
                "fx" => fx.is_some(),
                "fy" => fy.is_some(),
                _ => {
                    let hint = if key == "fz" {
                        " (the vertical force is fy, + up, whatever the lab calls it: fy=Fz)"
                    } else {
                        ""
                    };
                    return Err(bad(
                        format!("unknown key {key:?}{hint}"),
                        "the keys are time, fx (fore-aft) and fy (vertical)",
                    ));
                }
            };
            if slot_taken {
                return Err(bad(
                    format!("{key} is given twice"),
                    "give each of time, fx, fy once",
                ));
            }
            if value.is_empty() {
                return Err(bad(
                    format!("{key}= names no column"),
                    format!("write the column's header name after {key}="),
                ));
            }
            match key.as_str() {
                "time" => time = Some(parse_time(value)?),
                "fx" => fx = Some(parse_force("fx", value)?),
                _ => fy = Some(parse_force("fy", value)?),
            }
        }
        let fx = fx.ok_or_else(|| {
            bad(
                "fx is missing",
                "name the fore-aft force column too, e.g. fx=Fx,fy=Fz",
            )
        })?;
        let fy = fy.ok_or_else(|| {
            bad(
                "fy is missing",
                "name the vertical force column too, e.g. fx=Fx,fy=Fz",
            )
        })?;
        Ok(ColumnMap { time, fx, fy })
    }
}

fn parse_time(value: &str) -> Result<TimeColumn, ColumnMapError> {
    if value.starts_with('-') || value.contains('*') {
        return Err(bad(
            format!("time={value}: time takes no sign or factor"),
            "give its unit instead: time=NAME:s, time=NAME:ms or time=NAME:frame",
        ));
    }
    let (name, unit) = match value.rsplit_once(':') {
        Some((name, unit)) => {
            let unit = match unit.trim().to_ascii_lowercase().as_str() {
                "s" => TimeUnit::Seconds,
                "ms" => TimeUnit::Milliseconds,
                "frame" | "frames" => TimeUnit::Frame,
                other => {
                    return Err(bad(
                        format!("time={value}: unknown time unit {other:?}"),
                        "use s, ms or frame (frame numbers, with the sampling rate given)",
                    ))
                }
            };
            (name.trim(), unit)
        }
        None => (value, TimeUnit::Seconds),
    };
    Ok(TimeColumn {
        name: name.to_string(),
        unit,
    })
}

fn parse_force(key: &str, value: &str) -> Result<ForceColumn, ColumnMapError> {
    let (negate, rest) = match value.strip_prefix('-') {
        Some(r) => (true, r.trim_start()),
        None => (false, value),
    };
    let (rest, unit) = match rest.rsplit_once(':') {
        Some((r, u)) => {
            let u = u.trim();
            let Some((unit, _)) = FORCE_UNITS.iter().find(|(n, _)| n.eq_ignore_ascii_case(u))
            else {
                let hint = if u.eq_ignore_ascii_case("bw") {
                    " (body weights: give the factor m·g instead, e.g. *706.3 for 72 kg)"
                } else {
                    ""
                };
                return Err(bad(
                    format!("{key}={value}: unknown force unit {u:?}{hint}"),
                    "use N, kN, daN or lbf, or a factor such as *1000",
                ));
            };
            (r.trim_end(), *unit)
        }
        None => (rest, "N"),
    };
    let (name, factor) = match rest.rsplit_once('*') {
        Some((name, f)) => {
            let factor: f64 = f.trim().parse().map_err(|_| {
                bad(
                    format!("{key}={value}: {:?} after '*' is not a number", f.trim()),
                    format!(
                        "write the factor as a plain number, e.g. {key}={}*1000",
                        name.trim()
                    ),
                )
            })?;
            if !(factor.is_finite() && factor > 0.0) {
                return Err(bad(
                    format!("{key}={value}: the factor must be a positive number"),
                    format!(
                        "flip the sign with a leading '-' instead: {key}=-{}",
                        name.trim()
                    ),
                ));
            }
            (name.trim(), factor)
        }
        None => (rest.trim(), 1.0),
    };
    if name.is_empty() {
        return Err(bad(
            format!("{key}={value} names no column"),
            format!("write the column's header name, e.g. {key}=F{}", &key[1..]),
        ));
    }
    Ok(ForceColumn {
        name: name.to_string(),
        negate,
        factor,
        unit,
    })
}

impl fmt::Display for ForceColumn {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.negate {
            f.write_str("-")?;
        }
        f.write_str(&self.name)?;
        if self.factor != 1.0 {
            write!(f, "*{}", self.factor)?;
        }
        if self.unit != "N" {
            write!(f, ":{}", self.unit)?;
        }
        Ok(())
    }
}

impl fmt::Display for ColumnMap {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(t) = &self.time {
            write!(f, "time={}", t.name)?;
            if t.unit != TimeUnit::Seconds {
                write!(f, ":{}", t.unit.suffix())?;
            }
            f.write_str(",")?;
        }
        write!(f, "fx={},fy={}", self.fx, self.fy)
    }
}

impl TryFrom<String> for ColumnMap {
    type Error = ColumnMapError;
    fn try_from(s: String) -> Result<ColumnMap, ColumnMapError> {
        s.parse()
    }
}

impl From<ColumnMap> for String {
    fn from(m: ColumnMap) -> String {
        m.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(s: &str) -> Result<ColumnMap, ColumnMapError> {
        s.parse()
    }

    #[test]
    fn the_documented_examples_parse_and_print_back() {
        let m = parse("time=Time:frame,fx=Fx,fy=Fy").unwrap();
        assert_eq!(m.time.as_ref().unwrap().unit, TimeUnit::Frame);
        assert_eq!((m.fx.scale(), m.fy.scale()), (1.0, 1.0));
        let m = parse("time=t_ms:ms,fx=-Fy,fy=Fz:kN").unwrap();
        assert_eq!(m.time.as_ref().unwrap().unit, TimeUnit::Milliseconds);
        assert_eq!((m.fx.scale(), m.fy.scale()), (-1.0, 1000.0));
        let m = parse("fx=Fx*0.5,fy=Fz*0.5").unwrap();
        assert!(m.time.is_none());
        assert_eq!(m.fy.scale(), 0.5);
        for s in [
            "time=Time:frame,fx=Fx,fy=Fy",
            "time=t_ms:ms,fx=-Fy,fy=Fz:kN",
            "fx=Fx*0.5,fy=Fz*0.5",
            "time=Zeit,fx=-Fx*2:lbf,fy=Fz:daN",
        ] {
            assert_eq!(parse(s).unwrap().to_string(), s);
            assert_eq!(
                parse(&parse(s).unwrap().to_string()).unwrap(),
                parse(s).unwrap()
            );
        }
        // 1 lbf = 4.4482216152605 N (exact by definition: 0.45359237 kg × 9.80665 m/s²).
        let m = parse("fx=a:lbf,fy=b:LBF").unwrap();
        assert_eq!(m.fx.scale(), 0.453_592_37 * 9.806_65);
        assert_eq!(m.fy.unit, "lbf");
    }

    #[test]
    fn spaces_case_and_order_do_not_matter() {
        let m = parse(" FY = Fz * 1000 , Time = Frame Nr : Frames, fx = - Fx ").unwrap();
        assert_eq!(m.fy.name, "Fz");
        assert_eq!(m.fy.scale(), 1000.0);
        assert_eq!(m.fx.scale(), -1.0);
        assert_eq!(m.time.unwrap().name, "Frame Nr");
    }

    #[test]
    fn mistakes_say_how_to_write_it() {
        let cases = [
            ("time=Time,fx=Fx", "fy is missing; name the vertical force column too, e.g. fx=Fx,fy=Fz"),
            ("fy=Fz", "fx is missing; name the fore-aft force column too, e.g. fx=Fx,fy=Fz"),
            ("fx=Fx,fy=Fy,fz=Fz", "unknown key \"fz\" (the vertical force is fy, + up, whatever the lab calls it: fy=Fz); the keys are time, fx (fore-aft) and fy (vertical)"),
            ("Fx,fy=Fz", "\"Fx\" has no '='; write each item as KEY=COLUMN, e.g. time=Time,fx=Fx,fy=Fz"),
            ("fx=Fx,fx=Fy,fy=Fz", "fx is given twice; give each of time, fx, fy once"),
            ("fx=Fx,fy=Fz:kg", "fy=Fz:kg: unknown force unit \"kg\"; use N, kN, daN or lbf, or a factor such as *1000"),
            ("fx=Fx,fy=Fz:BW", "fy=Fz:BW: unknown force unit \"BW\" (body weights: give the factor m·g instead, e.g. *706.3 for 72 kg); use N, kN, daN or lbf, or a factor such as *1000"),
            ("fx=Fx,fy=Fz*k", "fy=Fz*k: \"k\" after '*' is not a number; write the factor as a plain number, e.g. fy=Fz*1000"),
            ("fx=Fx*-1,fy=Fz", "fx=Fx*-1: the factor must be a positive number; flip the sign with a leading '-' instead: fx=-Fx"),
            // A factor of exactly 0 would zero the channel: not positive either.
            ("fx=Fx,fy=Fz*0", "fy=Fz*0: the factor must be a positive number; flip the sign with a leading '-' instead: fy=-Fz"),
            ("time=T:min,fx=Fx,fy=Fz", "time=T:min: unknown time unit \"min\"; use s, ms or frame (frame numbers, with the sampling rate given)"),
            ("time=-T,fx=Fx,fy=Fz", "time=-T: time takes no sign or factor; give its unit instead: time=NAME:s, time=NAME:ms or time=NAME:frame"),
            ("time=,fx=Fx,fy=Fz", "time= names no column; write the column's header name after time="),
            ("fx=-:kN,fy=Fz", "fx=-:kN names no column; write the column's header name, e.g. fx=Fx"),
        ];
        for (s, expected) in cases {
            assert_eq!(parse(s).unwrap_err().to_string(), expected, "{s}");
        }
    }

    #[test]
    fn serialises_as_its_text() {
        let m = parse("time=Time:frame,fx=Fx,fy=Fy*2").unwrap();
        let json = serde_json::to_string(&m).unwrap();
        assert_eq!(json, "\"time=Time:frame,fx=Fx,fy=Fy*2\"");
        let back: ColumnMap = serde_json::from_str(&json).unwrap();
        assert_eq!(back, m);
        assert!(serde_json::from_str::<ColumnMap>("\"fx=Fx\"").is_err());
    }
}

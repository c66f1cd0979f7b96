//! How some values are written in documents: name/value pairs as an object keyed by
//! name, a peak `[force, time]` as `{force_N, time_s}`. Each reader also takes the form
//! documents had before (an array of pairs, a two-number array), so that older
//! documents still read.

use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// `[(name, value), …]` as `{name: value, …}` (in order).
pub mod pairs {
    use super::*;

    /// Writes the pairs as an object.
    pub fn serialize<S: Serializer>(v: &[(String, f64)], s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(v.len()))?;
        for (k, x) in v {
            m.serialize_entry(k, x)?;
        }
        m.end()
    }

    /// Reads an object, or an array of `[name, value]` pairs (older documents).
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<(String, f64)>, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Form {
            Map(Map),
            Pairs(Vec<(String, f64)>),
        }
        struct Map(Vec<(String, f64)>);
        impl<'de> Deserialize<'de> for Map {
            fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Map, D::Error> {
                struct V;
                impl<'de> serde::de::Visitor<'de> for V {
                    type Value = Map;
                    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                        f.write_str("an object of numbers by name")
                    }
                    fn visit_map<A: serde::de::MapAccess<'de>>(
                        self,
                        mut a: A,
                    ) -> Result<Map, A::Error> {
                        let mut v = Vec::new();
                        while let Some((k, x)) = a.next_entry::<String, f64>()? {
                            v.push((k, x));
                        }
                        Ok(Map(v))
                    }
                }
                d.deserialize_map(V)
            }
        }
        Ok(match Form::deserialize(d)? {
            Form::Map(m) => m.0,
            Form::Pairs(p) => p,
        })
    }
}

/// A peak as written: force and time.
#[derive(Serialize, Deserialize)]
struct PeakForm {
    #[serde(rename = "force_N")]
    force_n: f64,
    time_s: f64,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum PeakIn {
    Named(PeakForm),
    Pair([f64; 2]),
}

impl From<PeakIn> for [f64; 2] {
    fn from(p: PeakIn) -> [f64; 2] {
        match p {
            PeakIn::Named(p) => [p.force_n, p.time_s],
            PeakIn::Pair(p) => p,
        }
    }
}

/// `[force_N, time_s]` as `{"force_N": …, "time_s": …}`.
pub mod peak {
    use super::*;

    /// Writes the peak as an object.
    pub fn serialize<S: Serializer>(v: &[f64; 2], s: S) -> Result<S::Ok, S::Error> {
        PeakForm {
            force_n: v[0],
            time_s: v[1],
        }
        .serialize(s)
    }

    /// Reads an object or a two-number array (older documents).
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 2], D::Error> {
        PeakIn::deserialize(d).map(Into::into)
    }
}

/// [`peak`] for a peak that may be absent (`null`).
pub mod opt_peak {
    use super::*;

    /// Writes the peak as an object, or `null`.
    pub fn serialize<S: Serializer>(v: &Option<[f64; 2]>, s: S) -> Result<S::Ok, S::Error> {
        v.map(|v| PeakForm {
            force_n: v[0],
            time_s: v[1],
        })
        .serialize(s)
    }

    /// Reads an object, a two-number array (older documents) or `null`.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<[f64; 2]>, D::Error> {
        Option::<PeakIn>::deserialize(d)
            .map(|p| p.map(Into::into))
            .map_err(|e| D::Error::custom(format!("a peak {{force_N, time_s}}: {e}")))
    }
}

#[cfg(test)]
mod tests {
    #[derive(serde::Serialize, serde::Deserialize, PartialEq, Debug)]
    struct T {
        #[serde(with = "super::pairs")]
        fitted: Vec<(String, f64)>,
        #[serde(with = "super::peak")]
        p: [f64; 2],
        #[serde(with = "super::opt_peak")]
        q: Option<[f64; 2]>,
    }

    #[test]
    fn pairs_and_peaks_are_objects_and_the_old_forms_still_read() {
        let t = T {
            fitted: vec![("k".into(), 1.5), ("eps".into(), 0.25)],
            p: [2400.0, 0.065],
            q: None,
        };
        let text = serde_json::to_string(&t).unwrap();
        assert_eq!(
            text,
            r#"{"fitted":{"k":1.5,"eps":0.25},"p":{"force_N":2400.0,"time_s":0.065},"q":null}"#
        );
        assert_eq!(serde_json::from_str::<T>(&text).unwrap(), t);
        let old = r#"{"fitted":[["k",1.5],["eps",0.25]],"p":[2400.0,0.065],"q":[1.0,2.0]}"#;
        let read: T = serde_json::from_str(old).unwrap();
        assert_eq!(read.fitted, t.fitted);
        assert_eq!(read.q, Some([1.0, 2.0]));
    }
}

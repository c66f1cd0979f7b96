//! "Did you mean ...?": the closest known name to a misspelt one.
//!
//! Names are compared without regard to case, and with `-`, ` ` and `.` read as `_`, by the
//! Levenshtein edit distance (insertions, deletions and substitutions each cost 1).

/// The Levenshtein distance between `a` and `b`: the fewest single-character insertions,
/// deletions and substitutions that turn one into the other.
///
/// ```
/// assert_eq!(takeoff_io::suggest::edit_distance("time", "time_s"), 2);
/// assert_eq!(takeoff_io::suggest::edit_distance("kitten", "sitting"), 3);
/// ```
pub fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    // One row of the dynamic-programming table at a time.
    let mut previous: Vec<usize> = (0..=b.len()).collect();
    let mut current = vec![0; b.len() + 1];
    for (i, ca) in a.iter().enumerate() {
        current[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let substitution = previous[j] + usize::from(ca != cb);
            current[j + 1] = substitution.min(previous[j + 1] + 1).min(current[j] + 1);
        }
        std::mem::swap(&mut previous, &mut current);
    }
    previous[b.len()]
}

/// `name` lowercased, with `-`, ` ` and `.` read as `_`.
fn normalise(name: &str) -> String {
    name.trim()
        .chars()
        .map(|c| match c {
            '-' | ' ' | '.' => '_',
            c => c.to_ascii_lowercase(),
        })
        .collect()
}

/// The distance used for suggestions: [`edit_distance`] of the normalised names.
pub fn name_distance(a: &str, b: &str) -> usize {
    edit_distance(&normalise(a), &normalise(b))
}

/// The candidate closest to `name`, if it is close enough to be a likely misspelling:
/// at most 2 edits, or at most half the length of the longer name for long names.
///
/// Ties go to the earlier candidate.
///
/// ```
/// use takeoff_io::suggest::closest;
/// assert_eq!(closest("Fy", ["time_s", "fx_N", "fy_N"]), Some("fy_N"));
/// assert_eq!(closest("mass", ["mass_kg", "leg_length_m"]), Some("mass_kg"));
/// assert_eq!(closest("colour", ["mass_kg", "leg_length_m"]), None);
/// ```
pub fn closest<'a, I>(name: &str, candidates: I) -> Option<&'a str>
where
    I: IntoIterator<Item = &'a str>,
{
    let mut best: Option<(&'a str, usize)> = None;
    for candidate in candidates {
        let d = name_distance(name, candidate);
        if best.is_none_or(|(_, bd)| d < bd) {
            best = Some((candidate, d));
        }
    }
    let (candidate, d) = best?;
    let longer = name.chars().count().max(candidate.chars().count());
    // A prefix match ("mass" for "mass_kg", "angle" for "angle_of_attack_deg") is always a
    // likely intention, whatever the distance.
    let prefix = normalise(candidate).starts_with(&normalise(name)) && name.trim().len() >= 3;
    if d <= 2.max(longer / 2) || prefix {
        Some(candidate)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances_of_known_pairs() {
        // Textbook values.
        assert_eq!(edit_distance("", ""), 0);
        assert_eq!(edit_distance("abc", ""), 3);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("flaw", "lawn"), 2);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(name_distance("FY_n", "fy_N"), 0);
        assert_eq!(name_distance("fy-N", "fy_N"), 0);
    }

    #[test]
    fn suggestions_for_common_misspellings() {
        let columns = ["time_s", "fx_N", "fy_N"];
        assert_eq!(closest("time", columns), Some("time_s"));
        assert_eq!(closest("Time (s)", columns), Some("time_s"));
        assert_eq!(closest("Fx", columns), Some("fx_N"));
        assert_eq!(closest("fy", columns), Some("fy_N"));
        assert_eq!(closest("vertical", columns), None);
        let keys = [
            "mass_kg",
            "touchdown_velocity_m_s",
            "leg_length_m",
            "angle_of_attack_deg",
        ];
        assert_eq!(closest("mass", keys), Some("mass_kg"));
        assert_eq!(closest("masss_kg", keys), Some("mass_kg"));
        assert_eq!(
            closest("angle_of_attack", keys),
            Some("angle_of_attack_deg")
        );
        assert_eq!(closest("leg_length", keys), Some("leg_length_m"));
        assert_eq!(
            closest("touchdown_velocity", keys),
            Some("touchdown_velocity_m_s")
        );
    }

    /// Long names allow half the longer name's length in edits: "angle_of_atack" is 5
    /// edits from "angle_of_attack_deg" (one t, then _deg), within 19 / 2 = 9, and not a
    /// prefix of it; "legs_lengths_mm" is 3 from "leg_length_m" (an s, an s, an m) within
    /// 15 / 2 = 7. Past half, nothing: "xxxxx_of_xxxxxx_deg" is 11 edits from
    /// "angle_of_attack_deg", more than 9.
    #[test]
    fn long_names_allow_half_their_length_in_edits() {
        let keys = ["mass_kg", "leg_length_m", "angle_of_attack_deg"];
        assert_eq!(name_distance("angle_of_atack", "angle_of_attack_deg"), 5);
        assert_eq!(closest("angle_of_atack", keys), Some("angle_of_attack_deg"));
        assert_eq!(name_distance("legs_lengths_mm", "leg_length_m"), 3);
        assert_eq!(closest("legs_lengths_mm", keys), Some("leg_length_m"));
        assert_eq!(closest("xxxxx_of_xxxxxx_deg", keys), None);
    }

    #[test]
    fn a_prefix_is_a_suggestion_from_three_characters_on() {
        // By hand: "ang" → "angle_of_attack_deg" is 16 insertions, more than
        // max(2, 19 / 2) = 9, so only the prefix rule suggests it; "an" (17 edits) is too
        // short a prefix to mean anything.
        let keys = ["angle_of_attack_deg"];
        assert_eq!(name_distance("ang", "angle_of_attack_deg"), 16);
        assert_eq!(
            closest("ang", keys),
            Some("angle_of_attack_deg"),
            "a 3-character prefix is a likely intention"
        );
        assert_eq!(
            closest("an", keys),
            None,
            "a 2-character prefix is not enough for a suggestion"
        );
    }
}

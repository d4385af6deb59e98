//! "Did you mean …?" for a mistyped key: the nearest of the names serde
//! expected there, by edit distance.

/// The candidate nearest to `word`, if it is near enough to be a typo of
/// it: at most 2 edits, and fewer than half the candidate's letters.
pub(crate) fn nearest<'a>(word: &str, candidates: &[&'a str]) -> Option<&'a str> {
    candidates
        .iter()
        .map(|c| (distance(word, c), *c))
        .filter(|(d, c)| *d <= 2 && 2 * d < c.chars().count())
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

/// The names in backticks after "expected" in serde's "unknown field `x`,
/// expected one of `a`, `b`" (or "expected `a` or `b`").
pub(crate) fn expected_names(message: &str) -> Vec<&str> {
    let Some((_, list)) = message.split_once("expected") else {
        return Vec::new();
    };
    list.split('`').skip(1).step_by(2).collect()
}

/// Levenshtein distance over chars (a transposition counts 2).
pub fn distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diag = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let up = row[j + 1];
            row[j + 1] = (diag + usize::from(ca != *cb)).min(up + 1).min(row[j] + 1);
            diag = up;
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn typos_find_their_key_and_strangers_find_none() {
        let keys = ["l3", "mass", "com", "inertia", "closer"];
        for (typo, want) in [
            ("mas", Some("mass")),
            ("masss", Some("mass")),
            ("closr", Some("closer")),
            ("inertai", Some("inertia")),
            ("zzzzzzz", None),
            ("x", None),
        ] {
            assert_eq!(nearest(typo, &keys), want, "{typo}");
        }
        let msg = "unknown field `mas`, expected one of `l3`, `mass`, `com`";
        assert_eq!(expected_names(msg), ["l3", "mass", "com"]);
        assert_eq!(
            expected_names("unknown field `a`, expected `b` or `c`"),
            ["b", "c"]
        );
        assert!(expected_names("unknown field `a`, there are no fields").is_empty());
    }
}

//! A pair of numbers that the shell split in two (`--base -0.9 -0.9`): clap
//! sees the second number as an unknown option ("unexpected argument
//! '-0'"), so say how to write it as one value instead.

/// The options that take several numbers as one value, and the separator.
const LISTS: [(&str, char, &str); 4] = [
    ("--base", ',', "X,Y"),
    ("--x", ':', "MIN:MAX"),
    ("--y", ':', "MIN:MAX"),
    ("--tau-max", ',', "A,B"),
];

/// The message for `args` (the command line, program name included) when
/// one of [`LISTS`] has its numbers in separate words, else None.
pub fn hint(args: &[String]) -> Option<String> {
    for (i, word) in args.iter().enumerate() {
        for (opt, sep, shape) in LISTS {
            let (first, rest) = match word.strip_prefix(opt) {
                Some("") => match args.get(i + 1) {
                    Some(v) => (v.as_str(), i + 2),
                    None => continue,
                },
                Some(v) => match v.strip_prefix('=') {
                    Some(v) => (v, i + 1),
                    None => continue,
                },
                None => continue,
            };
            let mut parts = vec![first];
            parts.extend(
                args[rest.min(args.len())..]
                    .iter()
                    .map(String::as_str)
                    .take_while(|w| is_number(w.trim_matches(sep))),
            );
            if parts.len() < 2 || !parts.iter().all(|p| is_number(p.trim_matches(sep))) {
                continue;
            }
            let joined: Vec<&str> = parts.iter().map(|p| p.trim_matches(sep)).collect();
            let value = joined.join(&sep.to_string());
            let why = match value.starts_with('-') {
                true => " (with the `=`, a leading minus is not read as an option)",
                false => "",
            };
            return Some(format!(
                "{opt} takes {shape} as one value, without spaces: write {opt}={value}{why}"
            ));
        }
    }
    None
}

fn is_number(w: &str) -> bool {
    !w.is_empty() && w.parse::<f64>().is_ok()
}

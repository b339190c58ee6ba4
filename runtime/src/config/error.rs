//! [`ConfigError`], why a config was refused, and the mapping of a parse error to it: the key path
//! from `serde_path_to_error` (`plant.m[1]`, `disturbance[1].amplitude`), the line and column from
//! the toml span, and for an unknown key or value the nearest valid one by `strsim`.

use serde_path_to_error::Path;

/// Why a config was refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ConfigError {
    /// Not valid TOML, a wrong type or length, or an unknown key or value.
    #[error("{}", parse_message(.message, .key, .line, .column))]
    Parse {
        /// What is wrong (for an unknown key or value: with the nearest valid one, if any).
        message: String,
        /// The key path of the offending value (`trajectory.radius`, `plant.m[1]`; `sliding.etta`
        /// for an unknown key); `None` for a TOML syntax error.
        key: Option<String>,
        /// The nearest valid key or value, for an unknown one.
        suggestion: Option<String>,
        /// 1-based line and column (in characters), when known.
        line: Option<usize>,
        column: Option<usize>,
    },
    /// A value out of its range.
    #[error("{field}: {message}")]
    Invalid { field: String, message: String },
}

fn parse_message(
    message: &str,
    key: &Option<String>,
    line: &Option<usize>,
    column: &Option<usize>,
) -> String {
    let mut s = String::new();
    if let (Some(l), Some(c)) = (line, column) {
        s.push_str(&format!("line {l}, column {c}: "));
    }
    if let Some(k) = key {
        s.push_str(&format!("`{k}`: "));
    }
    s.push_str(message);
    s
}

impl ConfigError {
    /// The field or key this error is about, if any.
    pub fn field(&self) -> Option<&str> {
        match self {
            ConfigError::Parse { key, .. } => key.as_deref(),
            ConfigError::Invalid { field, .. } => Some(field),
        }
    }

    /// A toml error on `text` as [`ConfigError::Parse`]; `path` is where deserializing stopped
    /// (`None` for a syntax error, found before deserializing).
    pub(super) fn from_toml(text: &str, path: Option<&Path>, e: &toml::de::Error) -> Self {
        let (line, column) = e.span().map(|span| position(text, span.start)).unzip();
        let key = path
            .filter(|p| p.iter().next().is_some())
            .map(Path::to_string);
        let (message, suggestion) = match unknown(e.message()) {
            Some(u) => {
                let suggestion = nearest(u.name, &u.expected);
                let mut m = format!("unknown {} `{}`", u.what, u.name);
                if let Some(s) = &suggestion {
                    m.push_str(&format!("; did you mean `{s}`?"));
                }
                m.push_str(&format!(" ({})", u.valid));
                (m, suggestion)
            }
            None => (e.message().to_string(), None),
        };
        ConfigError::Parse {
            message,
            key,
            suggestion,
            line,
            column,
        }
    }
}

/// 1-based line and column (in characters) of byte offset `at` of `text`.
fn position(text: &str, at: usize) -> (usize, usize) {
    // Never slice inside a character.
    let mut at = at.min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// An unknown field or variant, from serde's message for it.
struct Unknown<'a> {
    /// `key` or `value`.
    what: &'static str,
    name: &'a str,
    /// serde's list of the valid ones, "expected one of `a`, `b`" (or "there are no fields").
    valid: &'a str,
    /// The valid names.
    expected: Vec<&'a str>,
}

/// Reads serde's `unknown_field` / `unknown_variant` message ("unknown field `etta`, expected one
/// of `law`, `s0`, …"); `None` for any other message.
fn unknown(message: &str) -> Option<Unknown<'_>> {
    let (what, rest) = [("key", "unknown field `"), ("value", "unknown variant `")]
        .into_iter()
        .find_map(|(what, prefix)| Some((what, message.strip_prefix(prefix)?)))?;
    // The name is the user's and may hold anything; serde's list after it is plain.
    let end = ["`, expected ", "`, there are no "]
        .into_iter()
        .find_map(|sep| rest.rfind(sep))?;
    let (name, valid) = (&rest[..end], &rest[end + 3..]);
    let expected = valid.split('`').skip(1).step_by(2).collect();
    Some(Unknown {
        what,
        name,
        valid,
        expected,
    })
}

/// The candidate closest to `word` (normalized Damerau–Levenshtein similarity), if it is at least
/// half similar.
fn nearest(word: &str, candidates: &[&str]) -> Option<String> {
    candidates
        .iter()
        .map(|c| (strsim::normalized_damerau_levenshtein(word, c), *c))
        .filter(|(sim, _)| *sim >= 0.5)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, c)| c.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_serde_unknown_messages() {
        let u = unknown("unknown field `etta`, expected one of `law`, `eta`").unwrap();
        assert_eq!(
            (u.what, u.name, u.expected),
            ("key", "etta", vec!["law", "eta"])
        );
        let u = unknown("unknown field `a`, b`, expected `x` or `y`").unwrap();
        assert_eq!((u.name, u.valid), ("a`, b", "expected `x` or `y`"));
        let u = unknown("unknown variant `stpe`, expected one of `step`, `pulse`").unwrap();
        assert_eq!((u.what, u.name), ("value", "stpe"));
        assert!(unknown("unknown field `x`, there are no fields").is_some());
        assert!(unknown("invalid type: string \"big\", expected f64").is_none());
    }

    #[test]
    fn nearest_needs_a_close_candidate() {
        let keys = ["center", "radius", "period"];
        assert_eq!(nearest("raduis", &keys).as_deref(), Some("radius"));
        assert_eq!(nearest("perod", &keys).as_deref(), Some("period"));
        assert_eq!(nearest("colour", &keys), None);
        assert_eq!(nearest("x", &[]), None);
    }

    #[test]
    fn position_counts_characters() {
        assert_eq!(position("a = 1\nbé = 2", 10), (2, 4));
        assert_eq!(position("θ", 1), (1, 1));
        assert_eq!(position("", 5), (1, 1));
    }
}

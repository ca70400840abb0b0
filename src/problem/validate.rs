//! Checks of physical sense that serde cannot express: signs, ranges, consistency. Sections
//! push violations with their key path; the problem layer turns the first into an error with
//! the file, line and column.

/// One value that is not acceptable.
#[derive(Debug, Clone, PartialEq)]
pub struct Violation {
    /// Dotted key path (`track.lateral.pad_stiffness`).
    pub field: String,
    /// What was expected, with the unit.
    pub expected: String,
    /// What was found.
    pub found: String,
}

/// Longest run of a found value (characters) that a message echoes.
pub const ECHO_CHARS: usize = 60;

/// A number as messages print it: rounded to 12 significant digits (a difference of two
/// keys shows as `0.315`, not `0.31500000000000006`), in the shortest text that reads back
/// to that, in exponent form outside [1e-4, 1e15) (`1e300`, `0.075`, `-67800`, `1.9e-10`).
///
/// ```
/// use dither_opt::problem::fmt_number;
/// assert_eq!(fmt_number(1e300), "1e300");
/// assert_eq!(fmt_number(0.075), "0.075");
/// assert_eq!(fmt_number(-67.8e3), "-67800");
/// ```
pub fn fmt_number(value: f64) -> String {
    let value = format!("{value:.11e}").parse().unwrap_or(value);
    let size = value.abs();
    if value == 0.0 || !value.is_finite() || (1e-4..1e15).contains(&size) {
        format!("{value}")
    } else {
        format!("{value:e}")
    }
}

/// At most `max` characters of a text as a message echoes it: longer text is cut, and its
/// size in bytes said (`"aaaa... (10485760 bytes)"`).
pub fn elide(text: &str, max: usize) -> String {
    match text.char_indices().nth(max) {
        Some((cut, _)) => format!("{}... ({} bytes)", &text[..cut], text.len()),
        None => text.to_string(),
    }
}

/// A message with every quoted run (between `"` or `` ` ``) longer than [`ECHO_CHARS`] cut
/// by [`elide`], and the whole cut to `max` characters: found values are echoed, not
/// repeated whole.
pub fn elide_echoes(message: &str, max: usize) -> String {
    let mut out = String::with_capacity(message.len().min(max + 64));
    let mut rest = message;
    while let Some(open) = rest.find(['"', '`']) {
        let quote = rest[open..].chars().next().unwrap_or('"');
        out.push_str(&rest[..=open]);
        let inner = &rest[open + 1..];
        let close = closing_quote(inner, quote).unwrap_or(inner.len());
        out.push_str(&elide(&inner[..close], ECHO_CHARS));
        rest = &inner[close..];
        if let Some(q) = rest.strip_prefix(quote) {
            out.push(quote);
            rest = q;
        }
    }
    out.push_str(rest);
    elide(&out, max)
}

/// Byte offset of the quote that closes a run (a backslash escapes the next character).
fn closing_quote(text: &str, quote: char) -> Option<usize> {
    let mut escaped = false;
    for (i, c) in text.char_indices() {
        match c {
            '\\' if !escaped => escaped = true,
            c if c == quote && !escaped => return Some(i),
            _ => escaped = false,
        }
    }
    None
}

/// A found value as a violation shows it: numbers by [`fmt_number`], text cut by [`elide`].
pub trait Found {
    /// The text of the value in a message.
    fn shown(&self) -> String;
}

impl Found for f64 {
    fn shown(&self) -> String {
        fmt_number(*self)
    }
}

impl Found for f32 {
    fn shown(&self) -> String {
        fmt_number(f64::from(*self))
    }
}

macro_rules! found_integer {
    ($($t:ty),*) => {
        $(impl Found for $t {
            fn shown(&self) -> String {
                self.to_string()
            }
        })*
    };
}
found_integer!(u8, u16, u32, u64, usize, i8, i16, i32, i64, isize, bool);

impl Found for str {
    fn shown(&self) -> String {
        elide(self, ECHO_CHARS)
    }
}

impl Found for String {
    fn shown(&self) -> String {
        self.as_str().shown()
    }
}

impl<T: Found + ?Sized> Found for &T {
    fn shown(&self) -> String {
        (**self).shown()
    }
}

/// Collects violations while walking the problem's sections.
///
/// ```
/// use dither_opt::problem::Validator;
/// let mut v = Validator::default();
/// v.section("track", |v| v.positive("sleeper_mass", -1.0, "kg"));
/// assert_eq!(v.violations()[0].field, "track.sleeper_mass");
/// ```
#[derive(Debug, Default)]
pub struct Validator {
    prefix: Vec<String>,
    violations: Vec<Violation>,
}

impl Validator {
    fn path(&self, key: &str) -> String {
        let mut path = self.prefix.join(".");
        if !key.is_empty() {
            if !path.is_empty() && !key.starts_with('[') {
                path.push('.');
            }
            path.push_str(key);
        }
        path
    }

    /// Validates a nested table under `key`.
    pub fn section(&mut self, key: &str, check: impl FnOnce(&mut Validator)) {
        self.prefix.push(key.to_string());
        check(self);
        self.prefix.pop();
    }

    /// Validates the `index`-th entry of an array of tables under `key`.
    pub fn item(&mut self, key: &str, index: usize, check: impl FnOnce(&mut Validator)) {
        self.prefix.push(format!("{key}[{index}]"));
        check(self);
        self.prefix.pop();
    }

    /// Records a violation of `key` in the current section.
    pub fn fail(&mut self, key: &str, expected: impl Into<String>, found: impl Found) {
        let field = self.path(key);
        self.violations.push(Violation {
            field,
            expected: expected.into(),
            found: found.shown(),
        });
    }

    /// `value` must be a finite number.
    pub fn finite(&mut self, key: &str, value: f64, unit: &str) -> bool {
        if value.is_finite() {
            true
        } else {
            self.fail(key, format!("a finite number in {unit}"), value);
            false
        }
    }

    /// `value` must be finite and > 0.
    pub fn positive(&mut self, key: &str, value: f64, unit: &str) {
        if self.finite(key, value, unit) && value <= 0.0 {
            self.fail(key, format!("a positive value in {unit}"), value);
        }
    }

    /// `value` must be finite and >= 0.
    pub fn non_negative(&mut self, key: &str, value: f64, unit: &str) {
        if self.finite(key, value, unit) && value < 0.0 {
            self.fail(key, format!("a non-negative value in {unit}"), value);
        }
    }

    /// `value` must be finite and within `[min, max]`.
    pub fn in_range(&mut self, key: &str, value: f64, min: f64, max: f64, unit: &str) {
        if self.finite(key, value, unit) && !(min..=max).contains(&value) {
            self.fail(
                key,
                format!(
                    "a value in {unit} within [{}, {}]",
                    fmt_number(min),
                    fmt_number(max)
                ),
                value,
            );
        }
    }

    /// `[min, max]` must be an increasing, finite range (`key` names the pair, e.g.
    /// `band_hz`).
    pub fn increasing_range(&mut self, key: &str, min: f64, max: f64, unit: &str) {
        if !(min.is_finite() && max.is_finite()) {
            self.fail(
                key,
                format!("a finite range [min, max] in {unit}"),
                pair_text(min, max),
            );
        } else if min >= max {
            self.fail(
                key,
                format!("a range [min, max] in {unit} with min < max"),
                pair_text(min, max),
            );
        }
    }

    /// The violations found so far, in the order found.
    pub fn violations(&self) -> &[Violation] {
        &self.violations
    }

    /// Consumes the validator.
    pub fn into_violations(self) -> Vec<Violation> {
        self.violations
    }
}

/// A pair `[min, max]` as messages print it.
fn pair_text(min: f64, max: f64) -> String {
    format!("[{}, {}]", fmt_number(min), fmt_number(max))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_printed_compactly() {
        assert_eq!(fmt_number(1e300), "1e300");
        assert_eq!(fmt_number(-1e-300), "-1e-300");
        assert_eq!(fmt_number(0.075), "0.075");
        assert_eq!(fmt_number(190e-12), "1.9e-10");
        assert_eq!(fmt_number(0.0), "0");
        assert_eq!(fmt_number(0.46 - 0.145), "0.315");
        assert_eq!(fmt_number(f64::INFINITY), "inf");
        let mut v = Validator::default();
        v.positive("rim_thickness", -1e300, "m");
        assert_eq!(v.violations()[0].found, "-1e300");
    }

    #[test]
    fn long_echoes_are_cut_and_their_size_said() {
        let long = "x".repeat(1000);
        let cut = elide_echoes(
            &format!("invalid type: string \"{long}\", expected `a`"),
            500,
        );
        assert!(cut.contains("... (1000 bytes)\", expected `a`"), "{cut}");
        assert!(cut.len() < 200, "{cut}");
        assert_eq!(elide_echoes("a \"short\" one", 500), "a \"short\" one");
        assert_eq!(
            elide(&"\u{e9}".repeat(61), 60).len(),
            120 + "... (122 bytes)".len()
        );
    }
}

//! What a caller gives a component's variable before a run: the variable by name, the value
//! typed. Text appears only where people type it (`component.variable=value` on the command
//! line), read here once.

use crate::error::{Error, Result, Within, fail};
use crate::ssp::Value;
use crate::types::Type;
use std::fmt;
use std::str::FromStr;

/// One value for one variable of one component: a parameter, or an input's start value.
#[derive(Debug, Clone, PartialEq)]
pub struct Setting {
    /// The component, as the system names it.
    pub component: String,
    /// The variable, by any of its names.
    pub variable: String,
    /// The value, converted to the variable's type where that is exact ([`Value::to_type`]).
    pub value: Value,
}

impl Setting {
    /// `value` for `variable` of `component`.
    pub fn new(component: impl Into<String>, variable: impl Into<String>, value: impl Into<Value>) -> Setting {
        Setting { component: component.into(), variable: variable.into(), value: value.into() }
    }

    /// `value` for the variable at `path`, `component.variable` (split at the first '.': a
    /// variable's name may hold dots, a component's may not).
    pub fn at(path: &str, value: impl Into<Value>) -> Result<Setting> {
        let Some((component, variable)) = path.split_once('.') else {
            fail!(Setting, "'{path}' is not component.variable")
        };
        Ok(Setting::new(component, variable, value))
    }

    /// `component.variable`.
    pub fn path(&self) -> String {
        format!("{}.{}", self.component, self.variable)
    }
}

/// The command line's `component.variable=value`. The value is read by its form: `true` or
/// `false` a Boolean, a whole number an Integer, any other number a Real, text in double quotes
/// (or any other text) a String; [`Value::to_type`] then converts it to the variable's type
/// where that is exact, so `3` sets a Real and `1` a Boolean.
impl FromStr for Setting {
    type Err = Error;
    fn from_str(s: &str) -> Result<Setting> {
        let Some((path, text)) = s.split_once('=') else {
            fail!(Setting, "set {s}: expected component.variable=value")
        };
        Setting::at(path, Value::literal(text)).within(|| format!("set {s}"))
    }
}

/// As [`FromStr`] reads it back: Reals always with an exponent, Strings quoted, Binary in hex,
/// quoted.
impl fmt::Display for Setting {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}=", self.path())?;
        match &self.value {
            Value::Real(x) => write!(f, "{x:e}"),
            Value::Float32(x) => write!(f, "{x:e}"),
            Value::Boolean(b) => write!(f, "{b}"),
            Value::String(s) => write!(f, "\"{s}\""),
            Value::Binary(bytes) => write!(f, "\"{}\"", hex(bytes)),
            integer => write!(f, "{}", integer.integer().unwrap_or_default()),
        }
    }
}

/// Bytes as lowercase hexadecimal digits, two per byte (how traces and settings write Binary).
pub fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// Hexadecimal digits as bytes, two digits per byte; `None` if `text` is not that.
fn bytes_of_hex(text: &str) -> Option<Vec<u8>> {
    if !text.len().is_multiple_of(2) || !text.bytes().all(|b| b.is_ascii_hexdigit()) {
        return None;
    }
    (0..text.len()).step_by(2).map(|i| u8::from_str_radix(&text[i..i + 2], 16).ok()).collect()
}

impl Value {
    /// A value written as text, read by its form (see [`Setting`]'s [`FromStr`]): a whole
    /// number is an Integer if 32 bits hold it, else an Int64 or UInt64.
    pub fn literal(text: &str) -> Value {
        if let Some(quoted) = text.strip_prefix('"').and_then(|t| t.strip_suffix('"')) {
            return Value::String(quoted.to_string());
        }
        match text {
            "true" => Value::Boolean(true),
            "false" => Value::Boolean(false),
            _ => text
                .parse::<i32>()
                .map(Value::Integer)
                .or_else(|_| text.parse::<i64>().map(Value::Int64))
                .or_else(|_| text.parse::<u64>().map(Value::UInt64))
                .or_else(|_| text.parse::<f64>().map(Value::Real))
                .unwrap_or_else(|_| Value::String(text.to_string())),
        }
    }

    /// This value as a value of type `t`, where the conversion is exact: a number as a float
    /// that holds it (its nearest Float32 reads back as it), a whole number within range as an integer of any width,
    /// 0 or 1 as a Boolean, hexadecimal text as Binary. Anything else is refused, naming both
    /// types; the caller names the variable.
    pub fn to_type(&self, t: Type) -> Result<Value> {
        let kind = self.natural_type().name();
        if self.natural_type() == t || (t == Type::Enumeration32 && matches!(self, Value::Integer(_))) {
            return Ok(self.clone());
        }
        Ok(match (self, t) {
            (Value::String(s), Type::Binary) => match bytes_of_hex(s) {
                Some(bytes) => Value::Binary(bytes),
                None => fail!(Setting, "'{s}' is not Binary: give bytes as pairs of hexadecimal digits"),
            },
            (Value::Binary(b), Type::String) => fail!(Setting, "Binary {} for a String variable", hex(b)),
            (_, Type::Binary) => fail!(
                Setting,
                "{} for a Binary variable: give its bytes as hexadecimal digits, in double quotes if they read as a number",
                Shown(self)
            ),
            (Value::String(s), _) => fail!(Setting, "'{s}' is not a{} {}", article(t), t.name()),
            (_, Type::String) => fail!(Setting, "a {kind} value for a String variable: give the text in double quotes"),
            (Value::Real(x), Type::Float32) => match exact_float(*x) {
                Some(y) => Value::Float32(y),
                None if (*x as f32).is_infinite() => fail!(Setting, "{x} is beyond the range of a Float32"),
                None => fail!(Setting, "{x:?} is not exactly a Float32 (the nearest is {:?})", *x as f32),
            },
            (Value::Float32(x), Type::Float64) => Value::Real(f64::from(*x)),
            (Value::Boolean(_), _) => fail!(Setting, "a Boolean value for a{} {} variable", article(t), t.name()),
            (value, Type::Boolean) => match value.integer() {
                Some(i @ (0 | 1)) => Value::Boolean(i == 1),
                _ => fail!(Setting, "{} is not a Boolean (true/false)", Shown(value)),
            },
            (value, Type::Float64 | Type::Float32) => match value.integer() {
                Some(i) if t == Type::Float32 && (i as f32) as i128 == i => Value::Float32(i as f32),
                Some(i) if t == Type::Float64 && (i as f64) as i128 == i => Value::Real(i as f64),
                _ => fail!(Setting, "{} is not exactly a{} {}", Shown(value), article(t), t.name()),
            },
            (value, _) => {
                let whole = match value {
                    Value::Real(x) if x.fract() == 0.0 && x.abs() < 1.8e38 => Some(*x as i128),
                    Value::Float32(x) if x.fract() == 0.0 => Some(*x as i128),
                    other => other.integer(),
                };
                match whole.and_then(|i| Value::of_integer(t, i)) {
                    Some(v) => v,
                    None if whole.is_some() => {
                        fail!(Setting, "{} lies outside the range of a{} {}", Shown(value), article(t), t.name())
                    }
                    None => fail!(Setting, "{} is not a{} {}", Shown(value), article(t), t.name()),
                }
            }
        })
    }
}

/// The Float32 a Real given as decimal text stands for, if it is exactly one: its nearest
/// Float32, when that reads back (in its shortest decimal form) as the Real itself, so that the
/// text `0.1` is the Float32 0.1 while `1e-46` (which would become 0, or -0 from `-1e-46`) and
/// `16777217.0` (which would become 16777216) are refused, as the integer 16777217 is. A NaN or
/// infinity stays one (the range check decides on it); a finite value beyond the range is not a
/// Float32.
pub(super) fn exact_float(x: f64) -> Option<f32> {
    let y = x as f32;
    if !x.is_finite() {
        return Some(y);
    }
    (y.is_finite() && y.to_string().parse::<f64>() == Ok(x)).then_some(y)
}

/// "n" before a type name that starts with a vowel, for "an Integer".
pub(super) fn article(t: Type) -> &'static str {
    if t.name().starts_with(['A', 'E', 'I', 'O']) { "n" } else { "" }
}

/// A value as messages show it.
struct Shown<'v>(&'v Value);

impl fmt::Display for Shown<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Value::Real(x) => write!(f, "{x}"),
            Value::Float32(x) => write!(f, "{x}"),
            Value::Boolean(b) => write!(f, "{b}"),
            Value::String(s) => write!(f, "'{s}'"),
            Value::Binary(b) => write!(f, "{}", hex(b)),
            integer => write!(f, "{}", integer.integer().unwrap_or_default()),
        }
    }
}

impl From<f64> for Value {
    fn from(x: f64) -> Value {
        Value::Real(x)
    }
}

impl From<i32> for Value {
    fn from(i: i32) -> Value {
        Value::Integer(i)
    }
}

impl From<bool> for Value {
    fn from(b: bool) -> Value {
        Value::Boolean(b)
    }
}

impl From<&str> for Value {
    fn from(s: &str) -> Value {
        Value::String(s.to_string())
    }
}

impl From<String> for Value {
    fn from(s: String) -> Value {
        Value::String(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_command_line_form_reads_back_what_it_writes() {
        for text in ["a.x=2.5e-4", "a.x=3", "a.flag=true", "a.name=\"3\"", "a.name=\"\"", "a.b.c=-1e0"] {
            let s: Setting = text.parse().unwrap();
            assert_eq!(s.to_string().parse::<Setting>().unwrap(), s, "{text}");
        }
        let s: Setting = "IfpMirror.scan_speed=2e-4".parse().unwrap();
        assert_eq!(s, Setting::new("IfpMirror", "scan_speed", 2e-4));
        assert_eq!("m.label=abc".parse::<Setting>().unwrap().value, Value::String("abc".into()));
        assert!("m.x".parse::<Setting>().unwrap_err().to_string().contains("expected component.variable=value"));
        assert!(format!("{:#}", "x=1".parse::<Setting>().unwrap_err()).contains("'x' is not component.variable"));
    }

    #[test]
    fn only_exact_conversions_are_made() {
        assert_eq!(Value::Integer(3).to_type(Type::Float64).unwrap(), Value::Real(3.0));
        assert_eq!(Value::Real(7.0).to_type(Type::Int32).unwrap(), Value::Integer(7));
        assert_eq!(Value::Integer(1).to_type(Type::Boolean).unwrap(), Value::Boolean(true));
        assert!(Value::Real(7.5).to_type(Type::Int32).is_err());
        assert!(Value::Real(3e9).to_type(Type::Enumeration32).is_err());
        assert!(Value::Integer(2).to_type(Type::Boolean).is_err());
        assert!(Value::Boolean(true).to_type(Type::Float64).is_err());
        assert_eq!(Value::literal("abc").to_type(Type::Float64).unwrap_err().to_string(), "'abc' is not a Real");
        let e = Value::Integer(3).to_type(Type::String).unwrap_err().to_string();
        assert!(e.contains("double quotes"), "{e}");
    }

    #[test]
    fn a_float_takes_a_number_only_if_it_holds_it_exactly() {
        // Underflow to 0 or -0 is no more exact than 2^24 + 1, as a Real or an integer.
        for text in ["1e-46", "-1e-46", "16777217.0", "16777217", "0.333333333333", "1e39"] {
            let e = Value::literal(text).to_type(Type::Float32).err().unwrap_or_else(|| panic!("{text} taken"));
            assert!(e.to_string().contains("Float32"), "{e}");
        }
        let e = Value::literal("1e-46").to_type(Type::Float32).unwrap_err().to_string();
        assert_eq!(e, "1e-46 is not exactly a Float32 (the nearest is 0.0)");
        for (text, y) in [("0.1", 0.1f32), ("-2.5e-3", -2.5e-3), ("33554432", 33554432.0), ("0", 0.0), ("-0.0", -0.0)] {
            assert_eq!(Value::literal(text).to_type(Type::Float32).unwrap(), Value::Float32(y), "{text}");
        }
        assert!(Value::literal("9007199254740993").to_type(Type::Float64).is_err(), "2^53 + 1");
        assert_eq!(Value::literal("9007199254740994").to_type(Type::Float64).unwrap(), Value::Real(9007199254740994.0));
    }

    #[test]
    fn every_fmi3_type_takes_the_values_it_holds_and_refuses_the_others() {
        assert_eq!(Value::literal("200").to_type(Type::UInt8).unwrap(), Value::UInt8(200));
        let e = Value::literal("300").to_type(Type::UInt8).unwrap_err().to_string();
        assert_eq!(e, "300 lies outside the range of a UInt8");
        assert!(Value::literal("-1").to_type(Type::UInt64).is_err());
        assert_eq!(Value::literal("18446744073709551615").to_type(Type::UInt64).unwrap(), Value::UInt64(u64::MAX));
        assert_eq!(Value::literal("-9223372036854775808").to_type(Type::Int64).unwrap(), Value::Int64(i64::MIN));
        assert_eq!(Value::literal("0.1").to_type(Type::Float32).unwrap(), Value::Float32(0.1));
        assert!(Value::literal("1e39").to_type(Type::Float32).is_err(), "beyond f32");
        assert!(Value::literal("16777217").to_type(Type::Float32).is_err(), "2^24 + 1 is not a Float32");
        assert_eq!(Value::literal("0a0bff").to_type(Type::Binary).unwrap(), Value::Binary(vec![10, 11, 255]));
        assert_eq!(Value::literal("").to_type(Type::Binary).unwrap(), Value::Binary(Vec::new()));
        assert!(Value::literal("0a0").to_type(Type::Binary).is_err(), "odd number of digits");
        assert!(Value::literal("zz").to_type(Type::Binary).is_err());
        assert_eq!(Value::literal("7").to_type(Type::Enumeration64).unwrap(), Value::Int64(7));
        assert!(Value::literal("0010").to_type(Type::Binary).unwrap_err().to_string().contains("double quotes"));
        assert_eq!(Value::literal("\"0010\"").to_type(Type::Binary).unwrap(), Value::Binary(vec![0, 16]));
        let s = Setting::new("c", "b", Value::Binary(vec![1, 171]));
        assert_eq!(s.to_string(), "c.b=\"01ab\"");
    }
}

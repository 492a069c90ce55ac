//! What a caller gives a component's variable before a run: the variable by name, the value
//! typed. Text appears only where people type it (`component.variable=value` on the command
//! line), read here once.

use super::{base_type_name, value_type};
use crate::error::{Error, Result, Within, fail};
use crate::ssp::Value;
use model_description::BaseType;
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

/// As [`FromStr`] reads it back: Reals always with an exponent, Strings quoted.
impl fmt::Display for Setting {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}=", self.path())?;
        match &self.value {
            Value::Real(x) => write!(f, "{x:e}"),
            Value::Integer(i) => write!(f, "{i}"),
            Value::Boolean(b) => write!(f, "{b}"),
            Value::String(s) => write!(f, "\"{s}\""),
        }
    }
}

impl Value {
    /// A value written as text, read by its form (see [`Setting`]'s [`FromStr`]).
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
                .or_else(|_| text.parse::<f64>().map(Value::Real))
                .unwrap_or_else(|_| Value::String(text.to_string())),
        }
    }

    /// This value as a value of type `t`, where the conversion is exact: an Integer as a Real, a
    /// whole Real within range as an Integer, 0 or 1 as a Boolean. Anything else is refused,
    /// naming both types.
    pub fn to_type(&self, t: BaseType) -> Result<Value> {
        Ok(match (self, t) {
            (Value::Real(_), BaseType::Real)
            | (Value::Integer(_), BaseType::Integer | BaseType::Enumeration)
            | (Value::Boolean(_), BaseType::Boolean)
            | (Value::String(_), BaseType::String) => self.clone(),
            (Value::Integer(i), BaseType::Real) => Value::Real(f64::from(*i)),
            (Value::Real(x), BaseType::Integer | BaseType::Enumeration)
                if x.fract() == 0.0 && *x >= f64::from(i32::MIN) && *x <= f64::from(i32::MAX) =>
            {
                Value::Integer(*x as i32)
            }
            (Value::Integer(i @ (0 | 1)), BaseType::Boolean) => Value::Boolean(*i == 1),
            (Value::Real(_) | Value::Integer(_) | Value::Boolean(_), BaseType::String) => {
                fail!(Setting, "a {} value for a String variable: give the text in double quotes", value_type(self))
            }
            (Value::String(s), BaseType::Real) => fail!(Setting, "'{s}' is not a Real"),
            (Value::String(s), BaseType::Integer | BaseType::Enumeration) => fail!(Setting, "'{s}' is not an Integer"),
            (Value::Real(x), BaseType::Integer | BaseType::Enumeration) => fail!(Setting, "{x} is not an Integer"),
            (Value::String(s), BaseType::Boolean) => fail!(Setting, "'{s}' is not a Boolean (true/false)"),
            (Value::Integer(i), BaseType::Boolean) => fail!(Setting, "{i} is not a Boolean (true/false)"),
            (Value::Real(x), BaseType::Boolean) => fail!(Setting, "{x} is not a Boolean (true/false)"),
            (Value::Boolean(_), _) => fail!(Setting, "a Boolean value for a {} variable", base_type_name(t)),
        })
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
        assert_eq!(Value::Integer(3).to_type(BaseType::Real).unwrap(), Value::Real(3.0));
        assert_eq!(Value::Real(7.0).to_type(BaseType::Integer).unwrap(), Value::Integer(7));
        assert_eq!(Value::Integer(1).to_type(BaseType::Boolean).unwrap(), Value::Boolean(true));
        assert!(Value::Real(7.5).to_type(BaseType::Integer).is_err());
        assert!(Value::Real(3e9).to_type(BaseType::Enumeration).is_err());
        assert!(Value::Integer(2).to_type(BaseType::Boolean).is_err());
        assert!(Value::Boolean(true).to_type(BaseType::Real).is_err());
        assert_eq!(Value::literal("abc").to_type(BaseType::Real).unwrap_err().to_string(), "'abc' is not a Real");
        let e = Value::Integer(3).to_type(BaseType::String).unwrap_err().to_string();
        assert!(e.contains("double quotes"), "{e}");
    }
}

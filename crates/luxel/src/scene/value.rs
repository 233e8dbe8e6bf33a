//! A format-neutral tree of scene-file values, each with its byte span, so
//! that every error can point at the line and column it is about. TOML and
//! JSON files are both read into it.

use std::ops::Range;
use toml::de::{DeTable, DeValue};

/// A value and where it stands in the source.
#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    /// The value.
    pub value: Value,
    /// Byte range in the source text.
    pub span: Range<usize>,
}

/// A key of a table and where it stands.
#[derive(Clone, Debug, PartialEq)]
pub struct Entry {
    /// The key.
    pub key: String,
    /// Byte range of the key.
    pub key_span: Range<usize>,
    /// Its value.
    pub node: Node,
}

/// The value kinds of TOML and JSON.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// `true` / `false`.
    Bool(bool),
    /// An integer (out-of-range integers become floats).
    Int(i64),
    /// A float (may be NaN or infinite: the reader refuses those).
    Float(f64),
    /// A string.
    Str(String),
    /// An array.
    Array(Vec<Node>),
    /// A table, entries in file order.
    Table(Vec<Entry>),
    /// A TOML date or time, which no scene key takes.
    Datetime,
    /// JSON `null`, which no scene key takes.
    Null,
}

impl Value {
    /// The name of the value's type, as error messages say it.
    #[must_use]
    pub fn type_name(&self) -> &'static str {
        match self {
            Value::Bool(_) => "a boolean",
            Value::Int(_) => "an integer",
            Value::Float(_) => "a float",
            Value::Str(_) => "a string",
            Value::Array(_) => "an array",
            Value::Table(_) => "a table",
            Value::Datetime => "a date-time",
            Value::Null => "null",
        }
    }
}

/// Parses TOML text into a [`Node`] tree, or gives the syntax error's span
/// and message.
///
/// # Errors
/// The first syntax error: its byte range and the parser's message.
pub fn parse_toml(src: &str) -> Result<Node, (Range<usize>, String)> {
    let doc = DeTable::parse(src).map_err(|e| (e.span().unwrap_or(0..0), e.message().trim().to_string()))?;
    let span = doc.span();
    Ok(Node { value: table(doc.into_inner()), span })
}

fn table(t: DeTable<'_>) -> Value {
    Value::Table(
        t.into_iter()
            .map(|(k, v)| {
                let key_span = k.span();
                let node = node(v);
                Entry { key: k.into_inner().into_owned(), key_span, node }
            })
            .collect(),
    )
}

fn node(v: toml::Spanned<DeValue<'_>>) -> Node {
    let span = v.span();
    let value = match v.into_inner() {
        DeValue::String(s) => Value::Str(s.into_owned()),
        DeValue::Integer(i) => {
            let digits = i.as_str().replace('_', "");
            match i64::from_str_radix(&digits, i.radix()) {
                Ok(n) => Value::Int(n),
                // Beyond i64: kept as the number it is (readers then say it is too large).
                Err(_) if i.radix() == 10 => Value::Float(digits.parse().unwrap_or(f64::NAN)),
                Err(_) => Value::Float(if digits.starts_with('-') { f64::NEG_INFINITY } else { f64::INFINITY }),
            }
        }
        DeValue::Float(f) => Value::Float(f.as_str().replace('_', "").parse().unwrap_or(f64::NAN)),
        DeValue::Boolean(b) => Value::Bool(b),
        DeValue::Datetime(_) => Value::Datetime,
        DeValue::Array(a) => Value::Array(a.into_iter().map(node).collect()),
        DeValue::Table(t) => table(t),
    };
    Node { value, span }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn toml_tree_keeps_spans_and_order() {
        let src = "[b]\nz = 1\na = [1.5, \"x\"]\n";
        let root = parse_toml(src).unwrap();
        let Value::Table(top) = &root.value else { panic!() };
        let Value::Table(b) = &top[0].node.value else { panic!() };
        assert_eq!(b[0].key, "z");
        assert_eq!(&src[b[0].key_span.clone()], "z");
        assert_eq!(b[0].node.value, Value::Int(1));
        let Value::Array(a) = &b[1].node.value else { panic!() };
        assert_eq!(&src[a[0].span.clone()], "1.5");
        assert_eq!(a[1].value, Value::Str("x".into()));
    }

    #[test]
    fn toml_numbers() {
        let root = parse_toml("a = 1_000\nb = nan\nc = -inf\nd = 0x10\ne = 99999999999999999999\n").unwrap();
        let Value::Table(t) = root.value else { panic!() };
        assert_eq!(t[0].node.value, Value::Int(1000));
        assert!(matches!(t[1].node.value, Value::Float(f) if f.is_nan()));
        assert_eq!(t[2].node.value, Value::Float(f64::NEG_INFINITY));
        assert_eq!(t[3].node.value, Value::Int(16));
        assert_eq!(t[4].node.value, Value::Float(1e20));
    }

    #[test]
    fn toml_syntax_error_has_span() {
        let (span, msg) = parse_toml("a = [1, 2\n").unwrap_err();
        assert!(span.start > 0, "{span:?}");
        assert!(!msg.is_empty());
    }
}

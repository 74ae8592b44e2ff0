//! The YAML subset of KF-GINS configuration files: `key: value` lines, one level of nested
//! maps by indentation (`imunoise:` then indented keys), values that are plain or quoted
//! scalars or flow lists of numbers (`[1.0, 2.0, 3.0]`), `#` comments. Anything else (block
//! lists, multi-line values, anchors) is refused with its line.

use super::super::error::{NavInputError, NavInputErrorKind};

/// A value with the line it came from.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Entry {
    /// `key` or `parent.key`.
    pub(super) key: String,
    /// The value text: unquoted scalar, or the inside of `[...]` for lists.
    pub(super) value: Value,
    /// 1-based line.
    pub(super) line: u64,
}

/// A scalar or a flow list.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Value {
    Scalar(String),
    List(Vec<String>),
}

/// Parses `text` (named `file` in errors) into its entries in order.
pub(super) fn parse(text: &str, file: &str) -> Result<Vec<Entry>, NavInputError> {
    let mut entries = Vec::new();
    let mut parent: Option<(String, usize)> = None;
    for (i, raw) in text.lines().enumerate() {
        let line = (i + 1) as u64;
        let syntax = |problem: String| {
            NavInputError::new(file, line, None, NavInputErrorKind::Syntax { problem })
        };
        let content = strip_comment(raw).trim_end();
        if content.trim().is_empty() || content.trim() == "---" {
            continue;
        }
        let indent = content.len() - content.trim_start().len();
        if content[..indent].contains('\t') {
            return Err(syntax(
                "tabs are not allowed in YAML indentation".to_string(),
            ));
        }
        let body = content.trim_start();
        if body.starts_with("- ") || body == "-" {
            return Err(syntax(
                "block lists ('- item') are not supported; write lists as [a, b, c]".to_string(),
            ));
        }
        let Some((key, value)) = body.split_once(':') else {
            return Err(syntax(format!("expected 'key: value', found \"{body}\"")));
        };
        let key = key.trim();
        if key.is_empty() {
            return Err(syntax("empty key".to_string()));
        }
        let value = value.trim();
        let full_key = match &parent {
            Some((p, p_indent)) if indent > *p_indent => format!("{p}.{key}"),
            _ if indent > 0 => {
                return Err(syntax(format!(
                    "key '{key}' is indented but follows no 'parent:' line"
                )))
            }
            _ => {
                parent = None;
                key.to_string()
            }
        };
        if value.is_empty() {
            if indent > 0 {
                return Err(syntax(format!(
                    "key '{full_key}' has no value (only one level of nesting is supported)"
                )));
            }
            parent = Some((key.to_string(), indent));
            continue;
        }
        let value = if let Some(inner) = value.strip_prefix('[') {
            let inner = inner.strip_suffix(']').ok_or_else(|| {
                syntax(format!(
                    "list of '{full_key}' must close with ']' on the same line"
                ))
            })?;
            let items: Vec<String> = if inner.trim().is_empty() {
                Vec::new()
            } else {
                inner
                    .split(',')
                    .map(|s| unquote(s.trim()).to_string())
                    .collect()
            };
            Value::List(items)
        } else {
            Value::Scalar(unquote(value).to_string())
        };
        if let Some(first) = entries.iter().find(|e: &&Entry| e.key == full_key) {
            return Err(syntax(format!(
                "key '{full_key}' appears twice (first on line {})",
                first.line
            )));
        }
        entries.push(Entry {
            key: full_key,
            value,
            line,
        });
    }
    Ok(entries)
}

/// The line without a `#` comment (a `#` inside quotes is kept).
fn strip_comment(line: &str) -> &str {
    let mut quote: Option<char> = None;
    for (i, c) in line.char_indices() {
        match (quote, c) {
            (None, '"' | '\'') => quote = Some(c),
            (Some(q), c) if c == q => quote = None,
            (None, '#') if i == 0 || line[..i].ends_with([' ', '\t']) => return &line[..i],
            _ => {}
        }
    }
    line
}

fn unquote(s: &str) -> &str {
    for q in ['"', '\''] {
        if let Some(inner) = s.strip_prefix(q).and_then(|r| r.strip_suffix(q)) {
            return inner;
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nested_lists_scalars_and_comments() {
        let text = "a: \"./x#y.txt\" # comment\nlist: [ 1, 2.5,3 ]\nnoise:\n  arw: [0.1, 0.2, 0.3]\n  corrtime: 1.0\nb: -1\n";
        let e = parse(text, "c.yaml").unwrap();
        assert_eq!(e[0].value, Value::Scalar("./x#y.txt".into()));
        assert_eq!(
            e[1].value,
            Value::List(vec!["1".into(), "2.5".into(), "3".into()])
        );
        assert_eq!(e[2].key, "noise.arw");
        assert_eq!(e[3].key, "noise.corrtime");
        assert_eq!(e[3].line, 5);
        assert_eq!(e[4].key, "b");
    }

    #[test]
    fn unsupported_syntax_names_the_line() {
        let err = parse("a: 1\nb:\n  - 1\n", "c.yaml").unwrap_err();
        assert_eq!(err.line, 3);
        assert!(err.to_string().contains("block lists"), "{err}");
        let err = parse("a: [1, 2\n", "c.yaml").unwrap_err();
        assert!(err.to_string().contains("close with ']'"), "{err}");
        let err = parse("a: 1\na: 2\n", "c.yaml").unwrap_err();
        assert!(err.to_string().contains("appears twice"), "{err}");
    }
}

//! Parses PDDL domain and problem files into the [`crate::ast`] tree.
//!
//! Parsing runs in two stages: the lexer and [`crate::sexpr`] turn the text into nested
//! lists, then the functions here interpret the lists as PDDL. Names are compared in
//! lowercase. The parser never panics: every malformed input gives a [`ParseError`] that says
//! what was expected and what was found.

use crate::ast::*;
use crate::error::{ErrorKind, ParseError};
use crate::lexer::{tokenize, Token, TokenKind};
use crate::sexpr::{self, List, SExpr};
use crate::span::{LineIndex, Span};

/// Parses a domain file `(define (domain NAME) ...)`.
///
/// # Errors
///
/// A [`ParseError`] at the first mistake, or if `src` holds a problem rather than a domain.
///
/// # Examples
///
/// ```
/// let domain = catplan_pddl::parse_domain(
///     "(define (domain d) (:predicates (p ?x)) \
///      (:action a :parameters (?x) :precondition (p ?x) :effect (not (p ?x))))",
/// )
/// .unwrap();
/// assert_eq!(domain.actions[0].name.as_str(), "a");
/// ```
pub fn parse_domain(src: &str) -> Result<Domain, ParseError> {
    parse_with(src, |p, define, header| match header {
        Header::Domain(name) => p.domain(define, name),
        Header::Problem(h) => Err(p.error(
            ErrorKind::Unexpected,
            h.span(),
            "expected `(domain NAME)`, found `(problem`: this is a problem file, not a domain",
        )),
    })
}

/// Parses a problem file `(define (problem NAME) (:domain NAME) ...)`.
///
/// # Errors
///
/// A [`ParseError`] at the first mistake, or if `src` holds a domain rather than a problem.
pub fn parse_problem(src: &str) -> Result<Problem, ParseError> {
    parse_with(src, |p, define, header| match header {
        Header::Problem(name) => p.problem(define, name),
        Header::Domain(h) => Err(p.error(
            ErrorKind::Unexpected,
            h.span(),
            "expected `(problem NAME)`, found `(domain`: this is a domain file, not a problem",
        )),
    })
}

/// Parses a domain or a problem file, whichever `src` holds.
///
/// # Errors
///
/// A [`ParseError`] at the first mistake.
pub fn parse_file(src: &str) -> Result<PddlFile, ParseError> {
    parse_with(src, |p, define, header| match header {
        Header::Domain(name) => p.domain(define, name).map(PddlFile::Domain),
        Header::Problem(name) => p.problem(define, name).map(PddlFile::Problem),
    })
}

type Parsed<T> = Result<T, ParseError>;

/// The `(domain NAME)` or `(problem NAME)` list after `define`, with the name.
enum Header {
    Domain(Name),
    Problem(Name),
}

/// Runs both stages and `interpret`, which gets the `(define` list and its header.
fn parse_with<T>(src: &str, interpret: impl FnOnce(&Parser<'_>, &List<'_>, Header) -> Parsed<T>) -> Parsed<T> {
    let index = LineIndex::new(src);
    let tokens = tokenize(src)?;
    let reading = sexpr::read(src, &tokens, &index)?;
    let parser = Parser { src, index };
    let result = parser.define(&reading.top).and_then(|(define, header)| interpret(&parser, define, header));
    match (reading.unclosed, result) {
        // A mistake inside the lists (closed at the end of the input) usually explains why a
        // parenthesis is missing, so it is the better report; one found only at the end of
        // the input is not.
        (Some(unclosed), Err(e)) if e.span.start < unclosed.span.start => Err(e),
        (Some(unclosed), _) => Err(unclosed),
        (None, result) => result,
    }
}

/// The second stage: interprets lists as PDDL.
struct Parser<'s> {
    src: &'s str,
    index: LineIndex<'s>,
}

/// Reads the elements of a list one by one.
struct Cursor<'l, 'a> {
    list: &'l List<'a>,
    pos: usize,
}

impl<'l, 'a> Cursor<'l, 'a> {
    /// Starts after the list's first `skip` elements.
    fn new(list: &'l List<'a>, skip: usize) -> Self {
        Cursor { list, pos: skip }
    }

    fn peek(&self) -> Option<&'l SExpr<'a>> {
        self.list.items.get(self.pos)
    }

    fn next(&mut self) -> Option<&'l SExpr<'a>> {
        let item = self.list.items.get(self.pos);
        if item.is_some() {
            self.pos += 1;
        }
        item
    }

    fn rest(&mut self) -> &'l [SExpr<'a>] {
        let rest = self.list.items.get(self.pos..).unwrap_or(&[]);
        self.pos = self.list.items.len();
        rest
    }
}

/// Reserved words that cannot name a predicate in a condition or effect.
const CONNECTIVES: &[&str] = &[
    "and",
    "or",
    "not",
    "imply",
    "exists",
    "forall",
    "when",
    "preference",
    "=",
    "<",
    "<=",
    ">",
    ">=",
    "assign",
    "increase",
    "decrease",
    "scale-up",
    "scale-down",
];

impl<'s> Parser<'s> {
    fn error(&self, kind: ErrorKind, span: Span, message: impl Into<String>) -> ParseError {
        ParseError::new(kind, message, span, &self.index)
    }

    /// Describes what was found, for messages: `` `foo` ``, `` `(and ...)` ``, `` `)` ``.
    fn found(&self, item: Option<&SExpr<'_>>, list: &List<'_>) -> String {
        match item {
            Some(SExpr::Token(t)) => format!("`{}`", t.text),
            Some(SExpr::List(l)) if l.items.is_empty() => "`()`".to_string(),
            Some(SExpr::List(l)) => format!("`{} ...)`", l.opening()),
            None if list.closed => "`)`".to_string(),
            None => "end of input".to_string(),
        }
    }

    /// Returns the span to blame for `item` in `list`: the item, or the list's end.
    fn span_of(&self, item: Option<&SExpr<'_>>, list: &List<'_>) -> Span {
        match item {
            Some(e) => e.span(),
            None if list.closed => Span::new(list.span.end - 1, list.span.end),
            None => Span::empty(list.span.end),
        }
    }

    /// Returns ``"`)` to close `(and` opened at line L, column C"``.
    fn close_of(&self, list: &List<'_>) -> String {
        format!("`)` to close `{}` opened at {}", list.opening(), self.index.line_col(list.span.start))
    }

    /// The error for finding `item` in `list` where `expected` should be.
    fn unexpected(&self, item: Option<&SExpr<'_>>, list: &List<'_>, expected: &str) -> ParseError {
        let kind = match item {
            None if !list.closed => ErrorKind::UnexpectedEnd,
            _ => ErrorKind::Unexpected,
        };
        self.error(kind, self.span_of(item, list), format!("expected {expected}, found {}", self.found(item, list)))
    }

    /// Checks that the cursor is at the end of its list.
    fn end(&self, cursor: &mut Cursor<'_, '_>) -> Parsed<()> {
        match cursor.peek() {
            None => Ok(()),
            Some(item) => Err(self.unexpected(Some(item), cursor.list, &self.close_of(cursor.list))),
        }
    }

    /// Takes the next element of the list, which must be there.
    fn required<'l, 'a>(&self, cursor: &mut Cursor<'l, 'a>, expected: &str) -> Parsed<&'l SExpr<'a>> {
        let list = cursor.list;
        cursor.next().ok_or_else(|| self.unexpected(None, list, expected))
    }

    /// Takes the next element, which must be a name token.
    fn name(&self, cursor: &mut Cursor<'_, '_>, expected: &str) -> Parsed<Name> {
        let list = cursor.list;
        match cursor.next() {
            Some(SExpr::Token(t)) if t.kind == TokenKind::Name => Ok(name_of(t)),
            item => Err(self.unexpected(item, list, expected)),
        }
    }

    /// Takes the next element, which must be a list.
    fn list<'l, 'a>(&self, cursor: &mut Cursor<'l, 'a>, expected: &str) -> Parsed<&'l List<'a>> {
        let list = cursor.list;
        match cursor.next() {
            Some(SExpr::List(l)) => Ok(l),
            item => Err(self.unexpected(item, list, expected)),
        }
    }

    /// The source text of a span.
    fn text(&self, span: Span) -> String {
        span.slice(self.src).unwrap_or_default().to_string()
    }

    /// Finds the one `(define (domain|problem NAME) ...)` list at the top level.
    fn define<'l, 'a>(&self, top: &'l [SExpr<'a>]) -> Parsed<(&'l List<'a>, Header)> {
        let define = match top.first() {
            Some(SExpr::List(l)) if l.head().is_some_and(|t| lower(t) == "define") => l,
            Some(item) => {
                return Err(self.error(
                    ErrorKind::Unexpected,
                    item.span(),
                    format!("expected `(define`, found {}", self.found(Some(item), &empty_list())),
                ))
            }
            None => {
                return Err(self.error(
                    ErrorKind::UnexpectedEnd,
                    Span::empty(self.src.len()),
                    "expected `(define`, found end of input",
                ))
            }
        };
        if let Some(extra) = top.get(1) {
            return Err(self.error(
                ErrorKind::Unexpected,
                extra.span(),
                format!(
                    "expected end of input after the `(define` list, found {}",
                    self.found(Some(extra), &empty_list())
                ),
            ));
        }
        let mut cursor = Cursor::new(define, 1);
        let expected = "`(domain NAME)` or `(problem NAME)`";
        let header_list = self.list(&mut cursor, expected)?;
        let mut header = Cursor::new(header_list, 0);
        let (is_domain, keyword) = match header.next() {
            Some(SExpr::Token(t)) if lower(t) == "domain" => (true, t.text),
            Some(SExpr::Token(t)) if lower(t) == "problem" => (false, t.text),
            item => return Err(self.unexpected(item, header_list, expected)),
        };
        let name = self.name(&mut header, &format!("a name after `({keyword}`"))?;
        self.end(&mut header)?;
        Ok((define, if is_domain { Header::Domain(name) } else { Header::Problem(name) }))
    }

    // ----- Domains -------------------------------------------------------------------------

    fn domain(&self, define: &List<'_>, name: Name) -> Parsed<Domain> {
        let mut domain = Domain {
            name,
            requirements: Vec::new(),
            types: Vec::new(),
            constants: Vec::new(),
            predicates: Vec::new(),
            functions: Vec::new(),
            actions: Vec::new(),
            derived: Vec::new(),
            unsupported: Vec::new(),
            span: define.span,
        };
        let mut seen: Vec<&str> = Vec::new();
        let mut cursor = Cursor::new(define, 2);
        while let Some(item) = cursor.next() {
            let (section, keyword) = self.section(item, define, "`(:predicates` or `(:action`")?;
            let key = keyword.to_lowercase();
            const ONCE: &[&str] = &[":requirements", ":types", ":constants", ":predicates", ":functions"];
            if let Some(&once) = ONCE.iter().find(|&&k| k == key) {
                if seen.contains(&once) {
                    return Err(self.error(
                        ErrorKind::Duplicate,
                        section.span,
                        format!("duplicate `({keyword}` section: it may appear only once"),
                    ));
                }
                seen.push(once);
            }
            match key.as_str() {
                ":requirements" => domain.requirements = self.requirements(section)?,
                ":types" => domain.types = self.typed_list(&section.items[1..], section, Names::Plain, "object")?,
                ":constants" => {
                    domain.constants = self.typed_list(&section.items[1..], section, Names::Plain, "object")?
                }
                ":predicates" => domain.predicates = self.predicates(section)?,
                ":functions" => domain.functions = self.functions(section)?,
                ":action" => domain.actions.push(self.action(section)?),
                ":derived" => domain.derived.push(self.derived(section)?),
                ":durative-action" => {
                    domain.unsupported.push(self.unsupported(UnsupportedKind::DurativeAction, section.span))
                }
                ":process" => domain.unsupported.push(self.unsupported(UnsupportedKind::Process, section.span)),
                ":event" => domain.unsupported.push(self.unsupported(UnsupportedKind::Event, section.span)),
                ":constraints" => domain.unsupported.push(self.unsupported(UnsupportedKind::Constraints, section.span)),
                _ => {
                    return Err(self.error(
                        ErrorKind::Unexpected,
                        section.items[0].span(),
                        format!(
                            "unknown domain section `{keyword}`: expected `:requirements`, \
                             `:types`, `:constants`, `:predicates`, `:functions`, `:action`, \
                             `:derived` or `:durative-action`"
                        ),
                    ))
                }
            }
        }
        Ok(domain)
    }

    /// Checks that `item` is a section `(:keyword ...)` and returns it with its keyword.
    fn section<'l, 'a>(
        &self,
        item: &'l SExpr<'a>,
        define: &List<'_>,
        examples: &str,
    ) -> Parsed<(&'l List<'a>, &'a str)> {
        match item {
            SExpr::List(l) => match l.head() {
                Some(t) if t.kind == TokenKind::Keyword => Ok((l, t.text)),
                _ => Err(self.unexpected(
                    Some(item),
                    define,
                    &format!("a section such as {examples} (a keyword after `(`)"),
                )),
            },
            SExpr::Token(_) => Err(self.unexpected(
                Some(item),
                define,
                &format!("a section such as {examples}, or {}", self.close_of(define)),
            )),
        }
    }

    fn unsupported(&self, kind: UnsupportedKind, span: Span) -> Unsupported {
        Unsupported { kind, text: self.text(span), span }
    }

    fn requirements(&self, section: &List<'_>) -> Parsed<Vec<Name>> {
        let mut cursor = Cursor::new(section, 1);
        let mut requirements = Vec::new();
        while let Some(item) = cursor.next() {
            match item {
                SExpr::Token(t) if t.kind == TokenKind::Keyword => requirements.push(Name::new(&t.text[1..], t.span)),
                _ => {
                    return Err(self.unexpected(
                        Some(item),
                        section,
                        &format!("a requirement such as `:strips`, or {}", self.close_of(section)),
                    ))
                }
            }
        }
        Ok(requirements)
    }

    fn predicates(&self, section: &List<'_>) -> Parsed<Vec<PredicateDecl>> {
        let mut predicates = Vec::new();
        let mut cursor = Cursor::new(section, 1);
        while let Some(item) = cursor.next() {
            let expected = format!("a predicate declaration `(name ?x ...)`, or {}", self.close_of(section));
            let SExpr::List(decl) = item else {
                return Err(self.unexpected(Some(item), section, &expected));
            };
            let mut inner = Cursor::new(decl, 0);
            let name = self.name(&mut inner, "a predicate name after `(`")?;
            let parameters = self.typed_list(inner.rest(), decl, Names::Variables, "object")?;
            predicates.push(PredicateDecl { name, parameters, span: decl.span });
        }
        Ok(predicates)
    }

    fn functions(&self, section: &List<'_>) -> Parsed<Vec<FunctionDecl>> {
        let mut functions = Vec::new();
        let mut pending = 0;
        let mut cursor = Cursor::new(section, 1);
        while let Some(item) = cursor.next() {
            match item {
                SExpr::List(decl) => {
                    let mut inner = Cursor::new(decl, 0);
                    let name = self.name(&mut inner, "a function name after `(`")?;
                    let parameters = self.typed_list(inner.rest(), decl, Names::Variables, "object")?;
                    functions.push(FunctionDecl {
                        ty: Type::Name(Name::new("number", Span::empty(decl.span.end))),
                        name,
                        parameters,
                        span: decl.span,
                    });
                }
                SExpr::Token(t) if t.kind == TokenKind::Dash && pending < functions.len() => {
                    let ty = self.ty(cursor.next(), section)?;
                    for f in &mut functions[pending..] {
                        f.ty = ty.clone();
                    }
                    pending = functions.len();
                }
                _ => {
                    return Err(self.unexpected(
                        Some(item),
                        section,
                        &format!("a function declaration `(name ?x ...)`, or {}", self.close_of(section)),
                    ))
                }
            }
        }
        Ok(functions)
    }

    /// `(:derived (p ?x - t ...) condition)`.
    fn derived(&self, section: &List<'_>) -> Parsed<DerivedRule> {
        let mut cursor = Cursor::new(section, 1);
        let expected = "a derived predicate `(name ?x - type ...)` after `(:derived`";
        let head = match self.required(&mut cursor, expected)? {
            SExpr::List(decl) => {
                let mut inner = Cursor::new(decl, 0);
                let name = self.name(&mut inner, "a predicate name after `(`")?;
                let parameters = self.typed_list(inner.rest(), decl, Names::Variables, "object")?;
                PredicateDecl { name, parameters, span: decl.span }
            }
            other => return Err(self.unexpected(Some(other), section, expected)),
        };
        let body = self.required(&mut cursor, "a condition after the derived predicate")?;
        let condition = self.condition(body, section)?;
        if let Some(extra) = cursor.next() {
            return Err(self.unexpected(Some(extra), section, &self.close_of(section)));
        }
        Ok(DerivedRule { head, condition, span: section.span })
    }

    fn action(&self, section: &List<'_>) -> Parsed<Action> {
        let mut cursor = Cursor::new(section, 1);
        let name = self.name(&mut cursor, "an action name after `(:action`")?;
        let mut action = Action { name, parameters: Vec::new(), precondition: None, effect: None, span: section.span };
        let mut seen: Vec<String> = Vec::new();
        while let Some(item) = cursor.next() {
            let expected = format!("`:parameters`, `:precondition` or `:effect`, or {}", self.close_of(section));
            let key = match item {
                SExpr::Token(t) if t.kind == TokenKind::Keyword => t,
                _ => return Err(self.unexpected(Some(item), section, &expected)),
            };
            let lower_key = lower(key);
            if !matches!(lower_key.as_str(), ":parameters" | ":precondition" | ":effect") {
                return Err(self.unexpected(Some(item), section, &expected));
            }
            if seen.contains(&lower_key) {
                return Err(self.error(
                    ErrorKind::Duplicate,
                    key.span,
                    format!("duplicate `{}` in `(:action {}`", key.text, action.name.original()),
                ));
            }
            seen.push(lower_key.clone());
            let value = self.required(&mut cursor, &format!("a value after `{}`", key.text))?;
            match lower_key.as_str() {
                ":parameters" => {
                    let SExpr::List(params) = value else {
                        return Err(self.unexpected(
                            Some(value),
                            section,
                            "a parameter list `(?x - type ...)` after `:parameters`",
                        ));
                    };
                    action.parameters = self.typed_list(&params.items, params, Names::Variables, "object")?;
                }
                ":precondition" => action.precondition = Some(self.condition(value, section)?),
                _ => action.effect = Some(self.effect(value, section)?),
            }
        }
        Ok(action)
    }

    // ----- Typed lists ---------------------------------------------------------------------

    /// Parses `a b - t c - (either u v) d` (or the same with variables) into typed names;
    /// names without a type get `default`. `list` is the list the items belong to.
    fn typed_list(&self, items: &[SExpr<'_>], list: &List<'_>, names: Names, default: &str) -> Parsed<Vec<TypedName>> {
        let mut out: Vec<TypedName> = Vec::new();
        let mut pending = 0;
        let mut iter = items.iter();
        while let Some(item) = iter.next() {
            match item {
                SExpr::Token(t) if t.kind == TokenKind::Dash && pending < out.len() => {
                    let ty = self.ty(iter.next(), list)?;
                    for entry in &mut out[pending..] {
                        entry.ty = ty.clone();
                    }
                    pending = out.len();
                }
                SExpr::Token(t) if t.kind == names.kind() => {
                    let text = match names {
                        Names::Variables => &t.text[1..],
                        Names::Plain => t.text,
                    };
                    out.push(TypedName {
                        name: Name::new(text, t.span),
                        ty: Type::Name(Name::new(default, Span::empty(t.span.end))),
                    });
                }
                _ => {
                    let what = match names {
                        Names::Variables => "a variable such as `?x`",
                        Names::Plain => "a name",
                    };
                    let expected = if pending < out.len() {
                        format!("{what}, `- type`, or {}", self.close_of(list))
                    } else {
                        format!("{what} or {}", self.close_of(list))
                    };
                    return Err(self.unexpected(Some(item), list, &expected));
                }
            }
        }
        Ok(out)
    }

    /// Parses the type after a `-`: a name or `(either t1 t2 ...)`.
    fn ty(&self, item: Option<&SExpr<'_>>, list: &List<'_>) -> Parsed<Type> {
        let expected = "a type name or `(either ...)` after `-`";
        match item {
            Some(SExpr::Token(t)) if t.kind == TokenKind::Name => Ok(Type::Name(name_of(t))),
            Some(SExpr::List(either)) if either.head().is_some_and(|t| lower(t) == "either") => {
                let mut cursor = Cursor::new(either, 1);
                let mut types = Vec::new();
                while let Some(item) = cursor.next() {
                    match item {
                        SExpr::Token(t) if t.kind == TokenKind::Name => types.push(name_of(t)),
                        _ => {
                            return Err(self.unexpected(
                                Some(item),
                                either,
                                &format!("a type name or {}", self.close_of(either)),
                            ))
                        }
                    }
                }
                if types.is_empty() {
                    return Err(self.unexpected(None, either, "a type name after `(either`"));
                }
                Ok(Type::Either { types, span: either.span })
            }
            _ => Err(self.unexpected(item, list, expected)),
        }
    }

    // ----- Conditions ----------------------------------------------------------------------

    /// Parses a goal description; `parent` is the list it appears in, for messages.
    fn condition(&self, item: &SExpr<'_>, parent: &List<'_>) -> Parsed<Condition> {
        let span = item.span();
        let Some((list, head)) = self.open_form(item, parent, Form::Condition)? else {
            return Ok(Condition::And { parts: Vec::new(), span });
        };
        let mut cursor = Cursor::new(list, 1);
        match lower(head).as_str() {
            op @ ("and" | "or") => {
                let parts = self.operands(&mut cursor, Form::Condition, |item| self.condition(item, list))?;
                Ok(if op == "and" { Condition::And { parts, span } } else { Condition::Or { parts, span } })
            }
            "not" => {
                let inner = self.required(&mut cursor, "a condition after `(not`")?;
                let condition = Box::new(self.condition(inner, list)?);
                self.end(&mut cursor)?;
                Ok(Condition::Not { condition, span })
            }
            "imply" => {
                let a = self.required(&mut cursor, "a condition after `(imply`")?;
                let antecedent = Box::new(self.condition(a, list)?);
                let b = self.required(&mut cursor, "a second condition in `(imply`")?;
                let consequent = Box::new(self.condition(b, list)?);
                self.end(&mut cursor)?;
                Ok(Condition::Imply { antecedent, consequent, span })
            }
            q @ ("exists" | "forall") => {
                let (variables, body) =
                    self.quantified(&mut cursor, head, Form::Condition, |item| self.condition(item, list))?;
                Ok(if q == "exists" {
                    Condition::Exists { variables, body, span }
                } else {
                    Condition::Forall { variables, body, span }
                })
            }
            "=" => {
                let a = self.required(&mut cursor, "two terms after `(=`")?;
                let b = self.required(&mut cursor, "a second term in `(=`")?;
                self.end(&mut cursor)?;
                match (term_of(a), term_of(b)) {
                    (Some(left), Some(right)) => Ok(Condition::Equality { left, right, span }),
                    _ => Ok(Condition::Comparison {
                        op: Comparison::Equal,
                        left: self.num_expr(a, list)?,
                        right: self.num_expr(b, list)?,
                        span,
                    }),
                }
            }
            op @ ("<" | "<=" | ">" | ">=") => {
                let a = self.required(&mut cursor, &format!("two operands after `({op}`"))?;
                let b = self.required(&mut cursor, &format!("a second operand in `({op}`"))?;
                self.end(&mut cursor)?;
                Ok(Condition::Comparison {
                    op: match op {
                        "<" => Comparison::Less,
                        "<=" => Comparison::LessEqual,
                        ">" => Comparison::Greater,
                        _ => Comparison::GreaterEqual,
                    },
                    left: self.num_expr(a, list)?,
                    right: self.num_expr(b, list)?,
                    span,
                })
            }
            "preference" => Ok(Condition::Unsupported(self.unsupported(UnsupportedKind::Preference, span))),
            _ => self.atom(list, Terms::Any).map(Condition::Atom),
        }
    }

    /// Checks that a condition or an effect is a list with a head token and returns both;
    /// `None` for `()`, an empty `and`. `parent` is the list it appears in, for messages.
    fn open_form<'l, 'a>(
        &self,
        item: &'l SExpr<'a>,
        parent: &List<'_>,
        form: Form,
    ) -> Parsed<Option<(&'l List<'a>, &'l Token<'a>)>> {
        let list = match item {
            SExpr::List(l) => l,
            SExpr::Token(_) => {
                return Err(self.unexpected(
                    Some(item),
                    parent,
                    &format!("{} such as `(and ...)` or `(p ?x)`", form.noun()),
                ))
            }
        };
        match list.head() {
            Some(head) => Ok(Some((list, head))),
            None if list.items.is_empty() => Ok(None),
            None => Err(self.unexpected(list.items.first(), list, form.heads())),
        }
    }

    /// Parses the rest of an `(and ...)` (or `(or ...)`) with `parse`: lists of the `form`.
    fn operands<T>(
        &self,
        cursor: &mut Cursor<'_, '_>,
        form: Form,
        parse: impl Fn(&SExpr<'_>) -> Parsed<T>,
    ) -> Parsed<Vec<T>> {
        let list = cursor.list;
        let mut parts = Vec::new();
        while let Some(item) = cursor.next() {
            if let SExpr::Token(_) = item {
                return Err(self.unexpected(
                    Some(item),
                    list,
                    &format!("{} `(...)` or {}", form.noun(), self.close_of(list)),
                ));
            }
            parts.push(parse(item)?);
        }
        Ok(parts)
    }

    /// Parses the rest of a quantifier `(forall (?x - t ...) body)` (or `exists`): the
    /// variables, and the body (a `form`) with `parse`.
    fn quantified<T>(
        &self,
        cursor: &mut Cursor<'_, '_>,
        head: &Token<'_>,
        form: Form,
        parse: impl Fn(&SExpr<'_>) -> Parsed<T>,
    ) -> Parsed<(Vec<TypedName>, Box<T>)> {
        let variables = self.quantified_variables(cursor, head)?;
        let b = self.required(cursor, &format!("{} in `({}`", form.noun(), lower(head)))?;
        let body = Box::new(parse(b)?);
        self.end(cursor)?;
        Ok((variables, body))
    }

    /// Parses the rest of a `(not (p t1 ...))` of an effect or the initial state: the atom.
    fn negated_atom(&self, cursor: &mut Cursor<'_, '_>, terms: Terms) -> Parsed<Atom> {
        let list = cursor.list;
        let inner = cursor.next();
        let atom = match inner {
            Some(SExpr::List(a)) => self.atom(a, terms)?,
            _ => return Err(self.unexpected(inner, list, &format!("{} after `(not`", terms.atom()))),
        };
        self.end(cursor)?;
        Ok(atom)
    }

    /// Parses the `(?x - t ...)` list of a quantifier.
    fn quantified_variables(&self, cursor: &mut Cursor<'_, '_>, head: &Token<'_>) -> Parsed<Vec<TypedName>> {
        let list = cursor.list;
        match cursor.next() {
            Some(SExpr::List(vars)) => self.typed_list(&vars.items, vars, Names::Variables, "object"),
            item => {
                Err(self.unexpected(item, list, &format!("a variable list `(?x - type ...)` after `({}`", head.text)))
            }
        }
    }

    /// Parses an atom `(p t1 ...)`.
    fn atom(&self, list: &List<'_>, terms: Terms) -> Parsed<Atom> {
        self.atom_in(list, terms, Form::Condition.heads())
    }

    /// Parses an atom `(p t1 ...)`; `head` says what may come after `(`, for messages.
    fn atom_in(&self, list: &List<'_>, terms: Terms, head: &str) -> Parsed<Atom> {
        let mut cursor = Cursor::new(list, 0);
        let predicate = match cursor.next() {
            Some(SExpr::Token(t)) if t.kind == TokenKind::Name && !CONNECTIVES.contains(&lower(t).as_str()) => {
                name_of(t)
            }
            item => return Err(self.unexpected(item, list, head)),
        };
        let mut args = Vec::new();
        while let Some(item) = cursor.next() {
            match (term_of(item), terms) {
                (Some(term @ Term::Name(_)), _) | (Some(term @ Term::Variable(_)), Terms::Any) => args.push(term),
                _ => {
                    let what = terms.argument();
                    return Err(self.unexpected(Some(item), list, &format!("{what} or {}", self.close_of(list))));
                }
            }
        }
        Ok(Atom { predicate, args, span: list.span })
    }

    // ----- Effects -------------------------------------------------------------------------

    /// Parses an effect; `parent` is the list it appears in, for messages.
    fn effect(&self, item: &SExpr<'_>, parent: &List<'_>) -> Parsed<Effect> {
        let span = item.span();
        let Some((list, head)) = self.open_form(item, parent, Form::Effect)? else {
            return Ok(Effect::And { parts: Vec::new(), span });
        };
        let mut cursor = Cursor::new(list, 1);
        match lower(head).as_str() {
            "and" => {
                let parts = self.operands(&mut cursor, Form::Effect, |item| self.effect(item, list))?;
                Ok(Effect::And { parts, span })
            }
            "not" => Ok(Effect::Delete { atom: self.negated_atom(&mut cursor, Terms::Any)?, span }),
            "forall" => {
                let (variables, body) =
                    self.quantified(&mut cursor, head, Form::Effect, |item| self.effect(item, list))?;
                Ok(Effect::Forall { variables, body, span })
            }
            "when" => {
                let c = self.required(&mut cursor, "a condition after `(when`")?;
                let condition = self.condition(c, list)?;
                let e = self.required(&mut cursor, "an effect in `(when`")?;
                let effect = Box::new(self.effect(e, list)?);
                self.end(&mut cursor)?;
                Ok(Effect::When { condition, effect, span })
            }
            op @ ("assign" | "increase" | "decrease" | "scale-up" | "scale-down") => {
                let t = self.required(&mut cursor, &format!("a function after `({op}`"))?;
                let target = self.function_term(t, list, Terms::Any)?;
                let v = self.required(&mut cursor, &format!("a value in `({op}`"))?;
                let value = self.num_expr(v, list)?;
                self.end(&mut cursor)?;
                Ok(Effect::Numeric {
                    op: match op {
                        "assign" => NumericOp::Assign,
                        "increase" => NumericOp::Increase,
                        "decrease" => NumericOp::Decrease,
                        "scale-up" => NumericOp::ScaleUp,
                        _ => NumericOp::ScaleDown,
                    },
                    target,
                    value,
                    span,
                })
            }
            _ => self.atom_in(list, Terms::Any, Form::Effect.heads()).map(Effect::Add),
        }
    }

    // ----- Numeric expressions -------------------------------------------------------------

    /// Parses a function application `(f t1 ...)` or a bare `f`.
    fn function_term(&self, item: &SExpr<'_>, parent: &List<'_>, terms: Terms) -> Parsed<FunctionTerm> {
        match item {
            // A reserved word (`not`, `and`, ...) cannot name a function: written back as
            // `(not)` it would read as a connective.
            SExpr::Token(t) if t.kind == TokenKind::Name && !CONNECTIVES.contains(&lower(t).as_str()) => {
                Ok(FunctionTerm { name: name_of(t), args: Vec::new(), span: t.span })
            }
            SExpr::List(list) => {
                let atom = self.atom(list, terms)?;
                Ok(FunctionTerm { name: atom.predicate, args: atom.args, span: atom.span })
            }
            _ => Err(self.unexpected(Some(item), parent, "a function such as `(total-cost)`")),
        }
    }

    /// Parses a numeric expression.
    fn num_expr(&self, item: &SExpr<'_>, parent: &List<'_>) -> Parsed<NumExpr> {
        match item {
            SExpr::Token(t) if t.kind == TokenKind::Number => self.number(t, parent).map(NumExpr::Number),
            SExpr::Token(t) if t.kind == TokenKind::Name => {
                self.function_term(item, parent, Terms::Any).map(NumExpr::Function)
            }
            SExpr::List(list) => {
                let op = match list.head() {
                    Some(t) if t.kind == TokenKind::Dash => Some(ArithmeticOp::Subtract),
                    Some(t) if t.text == "+" => Some(ArithmeticOp::Add),
                    Some(t) if t.text == "*" => Some(ArithmeticOp::Multiply),
                    Some(t) if t.text == "/" => Some(ArithmeticOp::Divide),
                    _ => None,
                };
                let Some(op) = op else {
                    return self.function_term(item, parent, Terms::Any).map(NumExpr::Function);
                };
                let mut cursor = Cursor::new(list, 1);
                let mut args = Vec::new();
                while let Some(arg) = cursor.next() {
                    args.push(self.num_expr(arg, list)?);
                }
                if args.is_empty() {
                    return Err(self.unexpected(None, list, "an operand"));
                }
                Ok(NumExpr::Arithmetic { op, args, span: list.span })
            }
            _ => Err(self.unexpected(Some(item), parent, "a number or a numeric expression such as `(total-cost)`")),
        }
    }

    /// Converts a number token (which the lexer has checked) to a [`Number`].
    fn number(&self, token: &Token<'_>, list: &List<'_>) -> Parsed<Number> {
        Number::new(token.text, token.span).ok_or_else(|| {
            self.error(
                ErrorKind::InvalidToken,
                token.span,
                format!("expected a number in `{}`, found `{}`", list.opening(), token.text),
            )
        })
    }

    // ----- Problems ------------------------------------------------------------------------

    fn problem(&self, define: &List<'_>, name: Name) -> Parsed<Problem> {
        let mut domain_name: Option<Name> = None;
        let mut problem = Problem {
            name,
            domain: Name::new("", Span::default()),
            requirements: Vec::new(),
            objects: Vec::new(),
            init: Vec::new(),
            goal: None,
            metric: None,
            unsupported: Vec::new(),
            span: define.span,
        };
        let mut seen: Vec<String> = Vec::new();
        let mut cursor = Cursor::new(define, 2);
        while let Some(item) = cursor.next() {
            let (section, keyword) = self.section(item, define, "`(:init` or `(:goal`")?;
            let key = keyword.to_lowercase();
            if matches!(key.as_str(), ":domain" | ":requirements" | ":objects" | ":init" | ":goal" | ":metric") {
                if seen.contains(&key) {
                    return Err(self.error(
                        ErrorKind::Duplicate,
                        section.span,
                        format!("duplicate `({keyword}` section: it may appear only once"),
                    ));
                }
                seen.push(key.clone());
            }
            let mut inner = Cursor::new(section, 1);
            match key.as_str() {
                ":domain" => {
                    domain_name = Some(self.name(&mut inner, "a domain name after `(:domain`")?);
                    self.end(&mut inner)?;
                }
                ":requirements" => problem.requirements = self.requirements(section)?,
                ":objects" => {
                    problem.objects = self.typed_list(&section.items[1..], section, Names::Plain, "object")?
                }
                ":init" => {
                    while let Some(item) = inner.next() {
                        problem.init.push(self.init_element(item, section)?);
                    }
                }
                ":goal" => {
                    let g = self.required(&mut inner, "a condition after `(:goal`")?;
                    problem.goal = Some(self.condition(g, section)?);
                    self.end(&mut inner)?;
                }
                ":metric" => problem.metric = Some(self.metric(section)?),
                ":constraints" => {
                    problem.unsupported.push(self.unsupported(UnsupportedKind::Constraints, section.span))
                }
                ":length" => problem.unsupported.push(self.unsupported(UnsupportedKind::Length, section.span)),
                _ => {
                    return Err(self.error(
                        ErrorKind::Unexpected,
                        section.items[0].span(),
                        format!(
                            "unknown problem section `{keyword}`: expected `:domain`, \
                             `:requirements`, `:objects`, `:init`, `:goal` or `:metric`"
                        ),
                    ))
                }
            }
        }
        match domain_name {
            Some(d) => problem.domain = d,
            None => {
                return Err(self.error(
                    ErrorKind::UnexpectedEnd,
                    self.span_of(None, define),
                    format!("expected `(:domain NAME)` in `(define (problem {}`, found none", problem.name.original()),
                ))
            }
        }
        Ok(problem)
    }

    fn init_element(&self, item: &SExpr<'_>, section: &List<'_>) -> Parsed<InitElement> {
        let SExpr::List(list) = item else {
            return Err(self.unexpected(
                Some(item),
                section,
                &format!("an initial fact `(p a ...)` or {}", self.close_of(section)),
            ));
        };
        let span = list.span;
        let mut cursor = Cursor::new(list, 1);
        match list.head().map(lower).as_deref() {
            Some("=") => {
                let f = self.required(&mut cursor, "a function after `(=`")?;
                let function = self.function_term(f, list, Terms::Ground)?;
                let value = match cursor.next() {
                    Some(SExpr::Token(t)) if t.kind == TokenKind::Number => self.number(t, list)?,
                    item => return Err(self.unexpected(item, list, "a number in `(=`")),
                };
                self.end(&mut cursor)?;
                Ok(InitElement::FunctionValue { function, value, span })
            }
            Some("not") => Ok(InitElement::Not { atom: self.negated_atom(&mut cursor, Terms::Ground)?, span }),
            Some("at") if matches!(list.items.get(1), Some(SExpr::Token(t)) if t.kind == TokenKind::Number) => {
                Ok(InitElement::Unsupported(self.unsupported(UnsupportedKind::TimedInitialLiteral, span)))
            }
            _ => self.atom(list, Terms::Ground).map(InitElement::Atom),
        }
    }

    fn metric(&self, section: &List<'_>) -> Parsed<Metric> {
        let mut cursor = Cursor::new(section, 1);
        let expected = "`minimize` or `maximize` after `(:metric`";
        let optimization = match cursor.next() {
            Some(SExpr::Token(t)) if lower(t) == "minimize" => Optimization::Minimize,
            Some(SExpr::Token(t)) if lower(t) == "maximize" => Optimization::Maximize,
            item => return Err(self.unexpected(item, section, expected)),
        };
        let e = self.required(&mut cursor, "an expression such as `(total-cost)`")?;
        let expr = self.num_expr(e, section)?;
        self.end(&mut cursor)?;
        Ok(Metric { optimization, expr, span: section.span })
    }
}

/// Which tokens a typed list holds.
#[derive(Clone, Copy)]
enum Names {
    /// Names of types, constants or objects.
    Plain,
    /// Variables `?x`.
    Variables,
}

impl Names {
    fn kind(self) -> TokenKind {
        match self {
            Names::Plain => TokenKind::Name,
            Names::Variables => TokenKind::Variable,
        }
    }
}

/// Which terms an atom may have as arguments.
#[derive(Clone, Copy)]
enum Terms {
    /// Names only (the initial state).
    Ground,
    /// Names and variables.
    Any,
}

impl Terms {
    /// What an argument may be, for messages.
    fn argument(self) -> &'static str {
        match self {
            Terms::Ground => "an object name",
            Terms::Any => "a term (a name or a `?variable`)",
        }
    }

    /// What an atom looks like, for messages.
    fn atom(self) -> &'static str {
        match self {
            Terms::Ground => "a ground atom `(p a ...)`",
            Terms::Any => "an atom `(p ?x ...)`",
        }
    }
}

/// Which formula a list is read as: the two share their `(and ...)`, `()` and quantifiers.
#[derive(Clone, Copy)]
enum Form {
    /// A goal description (preconditions, goals, `when` conditions).
    Condition,
    /// An effect.
    Effect,
}

impl Form {
    /// One of them, for messages.
    fn noun(self) -> &'static str {
        match self {
            Form::Condition => "a condition",
            Form::Effect => "an effect",
        }
    }

    /// What may come after its `(`, for messages.
    fn heads(self) -> &'static str {
        match self {
            Form::Condition => "a predicate name or a connective such as `and` after `(`",
            Form::Effect => "a predicate name or `and`, `not`, `forall`, `when`, `increase` after `(`",
        }
    }
}

fn lower(token: &Token<'_>) -> String {
    token.text.to_lowercase()
}

fn name_of(token: &Token<'_>) -> Name {
    Name::new(token.text, token.span)
}

/// Returns the term a name or variable token stands for.
fn term_of(item: &SExpr<'_>) -> Option<Term> {
    match item {
        SExpr::Token(t) if t.kind == TokenKind::Name => Some(Term::Name(name_of(t))),
        SExpr::Token(t) if t.kind == TokenKind::Variable => Some(Term::Variable(Name::new(&t.text[1..], t.span))),
        _ => None,
    }
}

/// A list to pass where no enclosing list exists (at the top level).
fn empty_list() -> List<'static> {
    List { items: Vec::new(), span: Span::default(), closed: true }
}

//! JUnit XML, the test-report format CI systems read (`check --junit`, `run --junit`,
//! `merge --junit`, `diff --junit`): a document of test suites of test cases, each passing,
//! failing with a message, or passing with text for the log. Written with quick-xml; attribute
//! values and texts are escaped by [`esc_xml`], which also writes line breaks as `&#10;` (an XML
//! reader turns a raw line break in an attribute into a space).

use super::escape::esc_xml;
use quick_xml::events::attributes::Attribute;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, BytesText, Event};
use quick_xml::Writer;

/// A JUnit document.
#[derive(Debug, Clone, PartialEq)]
pub struct TestSuites {
    pub name: String,
    pub suites: Vec<TestSuite>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct TestSuite {
    pub name: String,
    /// `<properties>` (name, value), in order; none writes no `<properties>` element.
    pub properties: Vec<(String, String)>,
    pub cases: Vec<TestCase>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct TestCase {
    pub classname: String,
    pub name: String,
    pub result: CaseResult,
}

#[derive(Debug, Clone, PartialEq)]
pub enum CaseResult {
    /// Passed, nothing to say.
    Pass,
    /// Passed, with text for the CI log (`<system-out>`).
    PassWithOutput(String),
    /// Failed (`<failure type="error" message="…">text</failure>`).
    Failure { message: String, text: String },
}

impl TestSuite {
    fn failures(&self) -> usize {
        self.cases
            .iter()
            .filter(|c| matches!(c.result, CaseResult::Failure { .. }))
            .count()
    }
}

impl TestSuites {
    /// The document as text (UTF-8, two-space indentation, a final line break).
    pub fn to_xml(&self) -> String {
        let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
        let tests: usize = self.suites.iter().map(|s| s.cases.len()).sum();
        let failures: usize = self.suites.iter().map(TestSuite::failures).sum();
        let (t, f) = (tests.to_string(), failures.to_string());
        // Writing into a Vec cannot fail.
        let put = |w: &mut Writer<Vec<u8>>, e: Event| w.write_event(e).expect("write to a Vec");
        put(
            &mut w,
            Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)),
        );
        put(
            &mut w,
            Event::Start(element(
                "testsuites",
                &[
                    ("name", &self.name),
                    ("tests", &t),
                    ("failures", &f),
                    ("errors", "0"),
                ],
            )),
        );
        for s in &self.suites {
            write_suite(&mut w, s);
        }
        put(&mut w, Event::End(BytesEnd::new("testsuites")));
        let mut text = String::from_utf8(w.into_inner()).expect("the writer writes UTF-8");
        text.push('\n');
        text
    }
}

fn write_suite(w: &mut Writer<Vec<u8>>, s: &TestSuite) {
    let put = |w: &mut Writer<Vec<u8>>, e: Event| w.write_event(e).expect("write to a Vec");
    let (t, f) = (s.cases.len().to_string(), s.failures().to_string());
    put(
        w,
        Event::Start(element(
            "testsuite",
            &[
                ("name", &s.name),
                ("tests", &t),
                ("failures", &f),
                ("errors", "0"),
                ("skipped", "0"),
                ("time", "0"),
            ],
        )),
    );
    if !s.properties.is_empty() {
        put(w, Event::Start(BytesStart::new("properties")));
        for (k, v) in &s.properties {
            put(
                w,
                Event::Empty(element("property", &[("name", k), ("value", v)])),
            );
        }
        put(w, Event::End(BytesEnd::new("properties")));
    }
    for c in &s.cases {
        let open = element(
            "testcase",
            &[
                ("classname", &c.classname),
                ("name", &c.name),
                ("time", "0"),
            ],
        );
        let (tag, attrs, text) = match &c.result {
            CaseResult::Pass => {
                put(w, Event::Empty(open));
                continue;
            }
            CaseResult::PassWithOutput(text) => ("system-out", element("system-out", &[]), text),
            CaseResult::Failure { message, text } => (
                "failure",
                element("failure", &[("type", "error"), ("message", message)]),
                text,
            ),
        };
        put(w, Event::Start(open));
        put(w, Event::Start(attrs));
        put(w, Event::Text(BytesText::from_escaped(esc_xml(text))));
        put(w, Event::End(BytesEnd::new(tag)));
        put(w, Event::End(BytesEnd::new("testcase")));
    }
    put(w, Event::End(BytesEnd::new("testsuite")));
}

/// A start tag with `attrs`, each value escaped by [`esc_xml`].
fn element<'a>(name: &'a str, attrs: &[(&str, &str)]) -> BytesStart<'a> {
    let mut e = BytesStart::new(name);
    for (k, v) in attrs {
        let value = esc_xml(v).into_bytes();
        e.push_attribute(Attribute {
            key: quick_xml::name::QName(k.as_bytes()),
            value: value.into(),
        });
    }
    e
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_document_reads_back_with_its_counts_and_escaped_text() {
        let doc = TestSuites {
            name: "axlelife check".into(),
            suites: vec![TestSuite {
                name: "set <a>".into(),
                properties: vec![("route".into(), "r & s".into())],
                cases: vec![
                    TestCase {
                        classname: "c".into(),
                        name: "ok".into(),
                        result: CaseResult::Pass,
                    },
                    TestCase {
                        classname: "c".into(),
                        name: "bad".into(),
                        result: CaseResult::Failure {
                            message: "x = 1\nis not < 0".into(),
                            text: "line 1\nline \"2\"".into(),
                        },
                    },
                    TestCase {
                        classname: "c".into(),
                        name: "warn".into(),
                        result: CaseResult::PassWithOutput("warning: w".into()),
                    },
                ],
            }],
        };
        let x = doc.to_xml();
        assert!(x.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"axlelife check\" tests=\"3\" failures=\"1\" errors=\"0\">\n"), "{x}");
        assert!(
            x.contains("<testsuite name=\"set &lt;a&gt;\" tests=\"3\" failures=\"1\""),
            "{x}"
        );
        assert!(
            x.contains("<property name=\"route\" value=\"r &amp; s\"/>"),
            "{x}"
        );
        assert!(
            x.contains("<testcase classname=\"c\" name=\"ok\" time=\"0\"/>"),
            "{x}"
        );
        assert!(
            x.contains("<failure type=\"error\" message=\"x = 1&#10;is not &lt; 0\">line 1&#10;line &quot;2&quot;</failure>"),
            "{x}"
        );
        assert!(x.contains("<system-out>warning: w</system-out>"), "{x}");
        assert!(x.ends_with("</testsuites>\n"), "{x}");
        // A reader gets the message back, line break included.
        let mut r = quick_xml::Reader::from_str(&x);
        let mut messages = Vec::new();
        loop {
            match r.read_event().unwrap() {
                Event::Start(e) if e.name().as_ref() == b"failure" => {
                    let m = e.try_get_attribute("message").unwrap().unwrap();
                    messages.push(m.unescape_value().unwrap().into_owned());
                }
                Event::Eof => break,
                _ => {}
            }
        }
        assert_eq!(messages, ["x = 1\nis not < 0"]);
    }
}

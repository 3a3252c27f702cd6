//! A JUnit XML report of check gates, for CI systems that read one.

use crate::compare::Gate;

/// One scenario of a check, as JUnit sees it.
pub(crate) enum JunitCase<'a> {
    /// It ran: the path's verdict is the first test case of the suite named after the scenario
    /// (it fails when a path gate fails), then each gate is one.
    Gates {
        /// The scenario's name.
        scenario: &'a str,
        /// The path's verdict in one line.
        path: String,
        /// Whether every path gate holds.
        path_pass: bool,
        /// Its gates.
        gates: &'a [Gate],
    },
    /// It could not run: one errored case named after its file.
    Error {
        /// The scenario file.
        file: String,
        /// Why.
        message: &'a str,
    },
}

/// `s` as XML text: control characters shown escaped as on a terminal ([`crate::text::terminal`];
/// XML 1.0 cannot hold them at all, not even as character references), then the markup
/// characters as entities.
fn escape(s: &str) -> String {
    crate::text::terminal(s)
        .replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The JUnit XML document of `cases`.
pub(crate) fn junit(cases: &[JunitCase<'_>]) -> String {
    let mut body = String::new();
    let (mut tests, mut failures, mut errors) = (0, 0, 0);
    for case in cases {
        match case {
            JunitCase::Gates {
                scenario,
                path,
                path_pass,
                gates,
            } => {
                let class = escape(scenario);
                tests += 1;
                let verdict = escape(path);
                if *path_pass {
                    body.push_str(&format!(
                        "    <testcase classname=\"{class}\" name=\"path\"><system-out>{verdict}</system-out></testcase>\n"
                    ));
                } else {
                    failures += 1;
                    body.push_str(&format!(
                        "    <testcase classname=\"{class}\" name=\"path\"><failure message=\"{verdict}\"/></testcase>\n"
                    ));
                }
                for g in gates.iter() {
                    tests += 1;
                    let name = escape(&g.metric);
                    if g.pass {
                        body.push_str(&format!(
                            "    <testcase classname=\"{class}\" name=\"{name}\"/>\n"
                        ));
                    } else {
                        failures += 1;
                        body.push_str(&format!(
                            "    <testcase classname=\"{class}\" name=\"{name}\"><failure message=\"{}\"/></testcase>\n",
                            escape(&g.failure_words())
                        ));
                    }
                }
            }
            JunitCase::Error { file, message } => {
                tests += 1;
                errors += 1;
                body.push_str(&format!(
                    "    <testcase classname=\"{}\" name=\"run\"><error message=\"{}\"/></testcase>\n",
                    escape(file),
                    escape(message)
                ));
            }
        }
    }
    format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n  <testsuite name=\"cosim check\" tests=\"{tests}\" failures=\"{failures}\" errors=\"{errors}\">\n{body}  </testsuite>\n</testsuites>\n"
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gates_and_errors_are_counted_and_escaped() {
        let gates = [
            Gate {
                question: Default::default(),
                metric: "a".into(),
                value: 1.0,
                limit: "<= 2".into(),
                pass: true,
            },
            Gate {
                question: Default::default(),
                metric: "b".into(),
                value: 3.0,
                limit: "<= 2".into(),
                pass: false,
            },
        ];
        let xml = junit(&[
            JunitCase::Gates {
                scenario: "s&1",
                path: "path SLIPS: <left>".into(),
                path_pass: false,
                gates: &gates,
            },
            JunitCase::Error {
                file: "x.toml".into(),
                message: "bad \"value\"",
            },
        ]);
        assert!(
            xml.contains("tests=\"4\" failures=\"2\" errors=\"1\""),
            "{xml}"
        );
        assert!(xml.contains("classname=\"s&amp;1\""), "{xml}");
        assert!(xml.contains("b = 3 not &lt;= 2"), "{xml}");
        assert!(xml.contains("bad &quot;value&quot;"), "{xml}");
        // The path's verdict leads the scenario's cases.
        let path = xml.find("name=\"path\"").unwrap();
        assert!(path < xml.find("name=\"a\"").unwrap(), "{xml}");
        assert!(xml.contains("path SLIPS: &lt;left&gt;"), "{xml}");
    }
}

"""The YAML reader refuses input that would crash, hang or silently mislead its callers."""

import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st
from shoring_common.yamldoc import (
    MAX_DEPTH,
    MAX_NODES,
    YamlDocument,
    YamlFileError,
    read_text,
)

from shoring_common import yamldoc

DEFAULT_LOADER = yamldoc.LOADER  # before the fixture below replaces it
# Every test runs with each loader this PyYAML has: libyaml's parser and the pure-Python one.
LOADERS = [yaml.SafeLoader] + ([yamldoc.CEventLoader] if yamldoc.CEventLoader else [])


@pytest.fixture(autouse=True, scope="module", params=LOADERS, ids=lambda loader: loader.__name__)
def loader(request):
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(yamldoc, "LOADER", request.param)
        yield request.param


def error_of(text):
    with pytest.raises(YamlFileError) as caught:
        YamlDocument(text, "in.yaml")
    return str(caught.value)


def test_a_plain_document_keeps_its_data_and_lines():
    doc = YamlDocument("a: 1\nb:\n  - x\n  - {c: 2.5}\n", "in.yaml")
    assert doc.data == {"a": 1, "b": ["x", {"c": 2.5}]}
    assert doc.lines[("b", 1, "c")] == 4


@pytest.mark.parametrize(
    "text, fragment",
    [
        ("a: &x [*x]\n", "an alias refers to itself"),
        ("a: " + "[" * 5000 + "]" * 5000 + "\n", "nesting deeper than"),
        ("a: " + "[" * (MAX_DEPTH + 2) + "]" * (MAX_DEPTH + 2) + "\n", "nesting deeper than"),
        ("{[1]: 2}\n", "a key must be a plain name"),
        ("a: 1\na: 2\n", "key 'a': appears twice"),
        ("- 1\n", "must hold a mapping"),
        ("a: !!python/object:os.system x\n", "YAML value not allowed"),
        ("a: [1\n", "YAML does not parse"),
        ("a: " + "[" * 200_000 + "]" * 200_000 + "\n", "nesting deeper than"),
        ("a: " + "{b: " * 3000 + "1" + "}" * 3000 + "\n", "nesting deeper than"),
        ("a: x\x00\n", "YAML does not parse: unacceptable character #x0000"),
        ("a: x\ud800\n", "YAML does not parse: unacceptable character #xd800"),
        ("a: !foo x\n", "YAML value not allowed"),
        ("a: &x 1\nb: *y\n", "in.yaml:2: YAML does not parse"),
    ],
)
def test_malformed_documents_are_refused_by_name(text, fragment):
    assert fragment in error_of(text)


def test_exponential_aliases_stop_at_the_node_limit():
    lines = ["l0: &l0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]"]
    for level in range(1, 7):  # 10^7 values if expanded
        refs = ", ".join([f"*l{level - 1}"] * 10)
        lines.append(f"l{level}: &l{level} [{refs}]")
    assert f"more than {MAX_NODES} values" in error_of("\n".join(lines) + "\n")


@pytest.mark.parametrize("value", [".nan", ".inf", "-.inf", "1" + "0" * 400])
def test_numbers_must_be_finite(value):
    doc = YamlDocument(f"a: {value}\n", "in.yaml")
    with pytest.raises(YamlFileError, match="key 'a': must be a finite number"):
        doc.number(("a",))


def test_number_and_integer_ranges():
    doc = YamlDocument("x: 5.5\nn: 4294967296\nm: 3\n", "in.yaml")
    assert doc.number(("x",), minimum=0, maximum=10) == 5.5
    with pytest.raises(YamlFileError, match="at most 5"):
        doc.number(("x",), maximum=5)
    with pytest.raises(YamlFileError, match="key 'n': must be at most 2147483647"):
        doc.integer(("n",), 0)
    with pytest.raises(YamlFileError, match="must be at most 2"):
        doc.integer(("m",), 0, maximum=2)


def test_text_that_is_not_utf8_is_named(tmp_path):
    path = tmp_path / "latin1.yaml"
    path.write_bytes(b"name: caf\xe9\n")
    with pytest.raises(YamlFileError, match=r"is not UTF-8 text \(byte 9 is 0xe9\)"):
        read_text(str(path))


yaml_values = st.recursive(
    st.none() | st.booleans() | st.floats() | st.integers() | st.text(max_size=8),
    lambda children: (
        st.lists(children, max_size=4) | st.dictionaries(st.text(max_size=5), children, max_size=4)
    ),
    max_leaves=20,
)


@settings(max_examples=150, deadline=None)
@given(yaml_values)
def test_generated_documents_load_or_fail_with_the_loader_error(value):
    text = yaml.safe_dump({"root": value})
    try:
        doc = YamlDocument(text, "gen.yaml")
    except YamlFileError:
        return
    assert repr(doc.data) == repr(yaml.safe_load(text))  # repr: NaN is not equal to itself
    try:
        doc.number(("root",))
    except YamlFileError:
        pass


@settings(max_examples=150, deadline=None)
@given(st.text(max_size=60))
def test_arbitrary_text_never_raises_anything_but_the_loader_error(text):
    try:
        YamlDocument(text, "gen.yaml")
    except YamlFileError:
        pass


def test_libyaml_parses_by_default_when_pyyaml_has_it():
    if yaml.__with_libyaml__:
        assert DEFAULT_LOADER is yamldoc.CEventLoader
        assert issubclass(yamldoc.CEventLoader, yaml.cyaml.CParser)
    else:
        assert DEFAULT_LOADER is yaml.SafeLoader and yamldoc.CEventLoader is None


DOCUMENT = """\
# a comment
name: "tower"   # trailing
rows:
  - {position: 1, reasons: [ok, no, 2.5e-3]}
  - position: 2
    reasons:
      - ok
text: |
  two
  lines
anchor: &a {x: 1}
again: *a
when: 2001-12-14
empty:
"""


def test_both_loaders_give_the_same_data_and_lines():
    docs = [YamlDocument(DOCUMENT, "in.yaml", loader=loader) for loader in LOADERS]
    assert all(doc.data == docs[0].data and doc.lines == docs[0].lines for doc in docs)
    assert docs[0].lines[("rows", 1, "reasons", 0)] == 7
    assert docs[0].lines[("when",)] == 13


MERGED = """\
base: &b {x: 1, y: [1, 2]}
derived: {<<: *b, y: 3}
items: !!set {a, b}
stamp: 2001-12-14t21:59:43.10-05:00
raw: !!binary aGVsbG8=
pairs: !!omap [{a: 1}, {b: 2}]
numbers: [0o17, 0x1F, 1_000, -.5, 1e3, true, off, ~, null, '1']
"""


@pytest.mark.parametrize("text", [DOCUMENT, MERGED])
def test_the_data_is_what_pyyaml_safe_load_builds(text):
    doc = YamlDocument(text, "in.yaml")
    assert doc.data == yaml.safe_load(text)
    if text is MERGED:
        assert doc.data["derived"] == {"x": 1, "y": 3}
    else:
        assert doc.data["again"] is doc.data["anchor"]  # an alias is the same object

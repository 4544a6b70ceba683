import pytest
from shoring_common.terms import (
    ANONYMOUS,
    Succ,
    TermSyntaxError,
    Var,
    format_term,
    parse_atom,
    parse_pattern,
    variables_of,
)


def test_pattern_with_variables_and_anonymous():
    assert parse_pattern("block(A,tower,LEVEL,_)") == (
        "block",
        Var("A"),
        "tower",
        Var("LEVEL"),
        ANONYMOUS,
    )


def test_successor_of_a_number_folds_to_an_integer():
    assert parse_atom("free(succ(succ(0)),1)") == ("free", 2, 1)


def test_successor_of_a_variable_stays_symbolic():
    assert parse_pattern("constructing(succ(PRE_LEV))") == ("constructing", Succ(Var("PRE_LEV")))


def test_format_round_trips():
    for text in ["moveTo(heap,a,1)", "block(A,tower,LEVEL,_)", "constructing(succ(X))", "done(0)"]:
        assert format_term(parse_pattern(text)) == text


def test_spaces_are_allowed():
    assert parse_atom(" position( tower , n , 1 ) ") == ("position", "tower", "n", 1)


def test_variables_in_order_of_appearance():
    pattern = parse_pattern("p(B,A,succ(B),_,C)")
    assert variables_of(pattern) == [Var("B"), Var("A"), Var("C")]


@pytest.mark.parametrize(
    "text, fragment",
    [
        ("block(a,heap", "expected"),
        ("block(a,,1)", "expected an argument"),
        ("Block(a)", "predicate name"),
        ("block(a) x", "unexpected text"),
        ("block(a;b)", "unexpected character"),
        ("block(f(x))", "nested term"),
    ],
)
def test_syntax_errors_say_where(text, fragment):
    with pytest.raises(TermSyntaxError, match=fragment):
        parse_pattern(text)


def test_ground_atoms_refuse_variables():
    with pytest.raises(TermSyntaxError, match="variable 'A'"):
        parse_atom("block(A,heap,0,0)")

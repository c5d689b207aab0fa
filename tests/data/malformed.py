"""Strategies (hypothesis) for the cells of a transcribed table, well formed or nearly, shared by the tests here."""

from hypothesis import strategies as st

#: Characters a malformed number is made of: ASCII number characters, white space (ASCII and not), digit
#: separators, other digits (Arabic-Indic, full-width, Devanagari), letters of nan and inf, and others.
ALPHABET = ("0123456789+-.eE_ \t\x0b\x0c\x1c\x1f\x00\x7f\xa0\u3000\u2003\u0661\u0669\uff11\u0967naifyINxX/"
            "\u00e9")
spaces = st.text(" \t\x1c\xa0\u3000", max_size=2)
digits = st.text("0123456789", min_size=0, max_size=25)


@st.composite
def numbers(draw):
    """Numbers as a transcription may write them, well formed or nearly: sign, digits, point, exponent, padding."""
    sign = draw(st.sampled_from(["", "+", "-", "--", "+-"]))
    whole, fraction = draw(digits), draw(digits)
    point = draw(st.sampled_from(["", ".", ".", ".."]))
    exponent = draw(st.sampled_from(["", "e", "E", "e+", "e-", "E-"])) + draw(st.text("0123456789", max_size=4))
    text = sign + whole + point + (fraction if point else "") + (exponent if draw(st.booleans()) else "")
    if draw(st.integers(0, 5)) == 0 and text:  # one character swapped for a digit separator or another digit
        at = draw(st.integers(0, len(text) - 1))
        text = text[:at] + draw(st.sampled_from("_\u0661\uff15\u0967 x")) + text[at + 1:]
    return draw(spaces) + text + draw(spaces)


cells = st.one_of(numbers(), st.text(ALPHABET, max_size=12),
                  st.sampled_from(["nan", "-inf", "Infinity", "1e400", "-1e-400", "4.9e-324", "2.2250738585072014e-308",
                                   "9007199254740993", "0.1", "-0", "0e0", "00000000000000000000000001.5",
                                   "1" * 30, "1." + "0" * 40, "1e-22", "1e22", "1e23", "123456789012345.6"]))

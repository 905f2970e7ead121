"""Comparing the numbers of a card with the numbers of the card re-rendered from the data: a number token
agrees with another to the precision it shows, and a line is compared with the rendered line of its shape."""

from __future__ import annotations

import re
from collections import defaultdict

#: A number token: not part of a word (``circle8``), an id (``h0.90``) or a longer number.
NUMBER = re.compile(r"(?<![\w.])[-+]?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?")


def _ulp(token: str) -> float:
    """The unit in the last place a number token shows (``"1.60"`` -> 0.01, ``"1.2e+06"`` -> 1e5)."""
    mantissa, _, exponent = token.lower().partition("e")
    decimals = len(mantissa.partition(".")[2])
    return 10.0 ** (int(exponent or 0) - decimals)


def same_number(a: str, b: str) -> bool:
    """Two number tokens agree when they differ by less than half the last place of the less precise one
    (``"65.4341"`` and ``"65.43411600299"`` agree, ``"75"`` and ``"75.0"`` too; ``"1.60"`` and ``"1.61"`` do not)."""
    if a == b:
        return True
    try:
        return abs(float(a) - float(b)) <= 0.5 * max(_ulp(a), _ulp(b)) * (1 + 1e-9)
    except OverflowError:  # digits of a hash read as a huge exponent ("5e409"): they agree only as equal text
        return False


def _shape(line: str) -> str:
    """A line with its numbers replaced by ``#``: lines of the same shape say the same thing about other values."""
    return " ".join(NUMBER.sub("#", line).split())


def number_problems(src: str, section: str, line0: int, lines: list[str], exp_lines: list[str]) -> list[str]:
    """Every number of ``lines`` (a section of the card) that the re-rendered section ``exp_lines`` contradicts.

    A card line equal to a rendered line is fine. Otherwise, if rendered lines of the same shape exist (same
    text, other numbers: a table row, a sentence with counts), the card line is compared with the closest of
    them and each differing number is a problem. A line of no rendered shape (prose reworded, or a card made by
    an older template) must only use numbers that the rendered section has. Rendered lines the card lacks are
    not problems (an older template had fewer rows); a missing section is.
    """
    problems = []
    exact = set(exp_lines)
    tokens = {t for line in exp_lines for t in NUMBER.findall(line)}
    by_shape: dict[str, list[list[str]]] = defaultdict(list)
    for line in exp_lines:
        nums = NUMBER.findall(line)
        if nums:
            by_shape[_shape(line)].append(nums)
    for k, line in enumerate(lines):
        if line in exact:
            continue
        nums = NUMBER.findall(line)
        if not nums:
            continue  # prose
        where = f"{src}:{line0 + k}: section '## {section}'"
        candidates = by_shape.get(_shape(line))
        if candidates:
            best = max(candidates, key=lambda want: sum(map(same_number, nums, want)))
            diffs = [f"{a} (data: {b})" for a, b in zip(nums, best, strict=True) if not same_number(a, b)]
            if diffs:
                problems.append(f"{where}: {', '.join(diffs)} in {line.strip()!r}")
        else:
            foreign = [n for n in nums if n not in tokens and not any(same_number(n, t) for t in tokens)]
            if foreign:
                problems.append(
                    f"{where}: {', '.join(foreign)} not computed from the data, in {line.strip()!r}"
                )
    return problems

"""Keyword errors in the caller's terms: the public function and the misspelt keyword, with close
matches (difflib), never an internal helper's name."""

from __future__ import annotations

import difflib
from typing import Iterable, Mapping


def unknown_keyword(function: str, keyword: str, accepted: Iterable[str]) -> TypeError:
    """TypeError("estimate_turbidity() got an unexpected keyword argument 'robust_modee'; did you
    mean 'robust_mode'?")."""
    names = sorted(set(accepted))
    close = difflib.get_close_matches(keyword, names, n=3, cutoff=0.6)
    if close:
        hint = "; did you mean %s?" % " or ".join(repr(c) for c in close)
    else:
        hint = " (accepted keywords: %s)" % ", ".join(names)
    return TypeError("%s() got an unexpected keyword argument %r%s" % (function, keyword, hint))


def check_keywords(function: str, given: Mapping[str, object], accepted: Iterable[str],
                   named: Iterable[str] = ()) -> None:
    """Raise unknown_keyword() for the first key of `given` (a **kwargs dict) not in `accepted`.
    named: the function's own named parameters, offered as suggestions too."""
    ok = set(accepted)
    for k in given:
        if k not in ok:
            raise unknown_keyword(function, k, ok | set(named))

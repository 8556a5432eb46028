# SPDX-License-Identifier: MIT
"""The controller argument string "key=value key2=value2 flag" (from WELCOME), parsed exactly as the C SDK's
args.c does: whitespace-separated, the last repeat of a key wins, floats computed in C float arithmetic."""

from __future__ import annotations

from .session import S, f32

_SPACE = " \t\n\r"


def _find(key: str):
    """The value of the last token whose key is key ("flag" alone: ""), or None."""
    if not key:
        return None
    found = None
    for tok in S.args.replace("\t", " ").replace("\n", " ").replace("\r", " ").split(" "):
        if not tok:
            continue
        if tok == key:
            found = ""
        elif tok.startswith(key + "="):
            found = tok[len(key) + 1 :]
    return found


def args() -> str:
    """The whole argument string ("" if none)."""
    return S.args


def arg_has(key: str) -> bool:
    return _find(key) is not None


def arg_is(key: str, value: str) -> bool:
    v = _find(key)
    return v is not None and value is not None and v == value


def arg_str(key: str, fallback=None):
    """The value of key as a string (ussr_arg_copy), or fallback if absent."""
    v = _find(key)
    return fallback if v is None else v


def _parse_int(s: str):
    i, neg = 0, False
    if s[:1] in ("-", "+"):
        neg, i = s[0] == "-", 1
    if i == len(s):
        return None
    limit = 2147483648 if neg else 2147483647
    u = 0
    for ch in s[i:]:
        if not "0" <= ch <= "9":
            return None
        d = ord(ch) - 48
        if u > (limit - d) // 10:
            return None
        u = u * 10 + d
    return -u if neg else u


def arg_int(key: str, fallback: int) -> int:
    """key as a decimal integer (int32), or fallback if absent or not an integer."""
    v = _find(key)
    r = _parse_int(v) if v is not None else None
    return fallback if r is None else r


def _pow10f(e: int) -> float:
    r, p = 1.0, 10.0
    while e:
        if e & 1:
            r = f32(r * p)
        p = f32(p * p)
        e >>= 1
    return r


_1E38F = f32(1e38)


def _parse_float(s: str):
    n, i, neg = len(s), 0, False
    mant, exp10, digits, point = 0, 0, 0, 0
    if s[:1] in ("-", "+"):
        neg, i = s[0] == "-", 1
    while i < n:
        ch = s[i]
        if ch == "." and not point:
            point = 1
        elif "0" <= ch <= "9":
            digits += 1
            if mant < 100000000:
                mant, exp10 = mant * 10 + ord(ch) - 48, exp10 - point
            else:
                exp10 += 0 if point else 1
        else:
            break
        i += 1
    if not digits:
        return None
    if i < n and s[i] in "eE":
        e = _parse_int(s[i + 1 :])
        if e is None:
            return None
        exp10 += max(-100, min(100, e))
        i = n
    if i != n:
        return None
    v = f32(mant)
    if mant == 0:
        exp10 = 0
    while exp10 > 38:
        v, exp10 = f32(v * _1E38F), exp10 - 38
    while exp10 < -38:
        v, exp10 = f32(v / _1E38F), exp10 + 38
    v = f32(v * _pow10f(exp10)) if exp10 >= 0 else f32(v / _pow10f(-exp10))
    return -v if neg else v


def arg_float(key: str, fallback: float) -> float:
    """key as a decimal float (a C float: -1.5, 2e-3), or fallback if absent or malformed."""
    v = _find(key)
    r = _parse_float(v) if v is not None else None
    return fallback if r is None else r


def arg_floats(key: str, max_count: int = 255) -> list:
    """The value of key as comma-separated floats (the first malformed one ends the list); [] if absent."""
    v = _find(key)
    if v is None:
        return []
    result = []
    for part in v.split(","):
        if len(result) >= max_count:
            break
        f = _parse_float(part)
        if f is None:
            break
        result.append(f)
    return result

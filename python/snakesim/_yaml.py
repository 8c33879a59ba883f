"""Python values <-> the YAML text a --set or --grid value is (internal)."""
import json
import math
import numbers


def value_text(value):
    """The YAML text of a Python value, as `--set key=TEXT` takes it.

    bool -> true/false; int -> digits; float -> shortest round-trip repr
    (the same double); str -> as given (read as YAML, as --set reads it);
    None -> null; lists, tuples and dicts -> JSON (a YAML flow value);
    NumPy scalars and arrays as their Python values.
    """
    if hasattr(value, "tolist") and not isinstance(value, (str, bytes)):
        value = value.tolist()  # NumPy scalars and arrays
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        v = float(value)
        if math.isnan(v):
            return ".nan"
        if math.isinf(v):
            return ".inf" if v > 0 else "-.inf"
        return repr(v)
    if isinstance(value, str):
        return value
    if isinstance(value, (list, tuple, dict)):
        return json.dumps(_plain(value))
    raise TypeError(f"cannot give a value of type {type(value).__name__} to a scenario key: {value!r}")


def _plain(value):
    if hasattr(value, "tolist") and not isinstance(value, (str, bytes)):
        value = value.tolist()
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        raise ValueError(f"non-finite number {value!r} inside a list or map")
    return value


def parse_value(text):
    """A sweep value's text back as a number when it is one, else the text."""
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return text


def to_yaml_text(tree):
    """A nested dict/list of plain values as YAML text (block maps, flow lists).

    Keys are written as given; scalars with value_text. Used by
    scenario_from_dict, whose text then goes through the one scenario reader.
    """
    lines = []
    _emit(tree, 0, lines)
    return "\n".join(lines) + "\n"


def _scalar(value):
    text = value_text(value)
    if isinstance(value, str):
        # plain, as in a hand-written file, unless YAML would read structure
        # into it: then double-quoted (JSON string syntax is YAML's)
        if text == "" or any(c in text for c in ":#{}[],&*!|>'\"%@`") or text != text.strip():
            return json.dumps(value)
    return text


def _emit(tree, indent, lines):
    pad = "  " * indent
    for key, value in tree.items():
        if isinstance(value, dict) and value:
            lines.append(f"{pad}{key}:")
            _emit(value, indent + 1, lines)
        else:
            lines.append(f"{pad}{key}: {_scalar(value)}")

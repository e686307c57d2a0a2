"""What the experiment tests share: the fields in which two summaries (dicts and lists of JSON)
differ, the keys in `skip` left out at every depth."""


def differences(a, b, skip=frozenset(), path=""):
    if isinstance(a, dict) and isinstance(b, dict):
        return [d for k in sorted(set(a) | set(b)) if k not in skip
                for d in differences(a.get(k), b.get(k), skip, f"{path}.{k}")]
    if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        return [d for i, (x, y) in enumerate(zip(a, b)) for d in differences(x, y, skip, f"{path}[{i}]")]
    return [] if a == b else [f"{path}: {a!r} != {b!r}"]

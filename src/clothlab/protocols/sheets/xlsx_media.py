"""Share identical pictures of a saved workbook (``score_sheet.xlsx``) as one media part.

The Task 3 template places one picture (the T-shirt template) at 50 anchors, all naming one
media part. openpyxl reads each anchor as its own image and writes a copy of the picture per
anchor, so a filled Task 3 workbook grew from 83 kB to 2.4 MB. :func:`share_media` rewrites the
saved package so every relationship to an identical picture names its first copy, and drops the
others; the cells, drawings and anchors are untouched.
"""

from __future__ import annotations

import hashlib
import os
import re
import zipfile

_MEDIA = re.compile(r"^xl/media/[^/]+$")


def share_media(path: str | os.PathLike[str]) -> int:
    """Rewrite the workbook at ``path`` in place with one media part per distinct picture.

    Args:
        path: A saved ``.xlsx`` package (not yet moved into place: it is rewritten in place).

    Returns:
        The number of duplicate media parts dropped.
    """
    with zipfile.ZipFile(path) as z:
        infos = z.infolist()
        data = {i.filename: z.read(i.filename) for i in infos}
    first: dict[bytes, str] = {}
    alias: dict[str, str] = {}
    for name in sorted((n for n in data if _MEDIA.match(n)), key=_natural):
        digest = hashlib.sha256(data[name]).digest()
        if digest in first:
            alias[name] = first[digest]
        else:
            first[digest] = name
    if not alias:
        return 0
    pattern = re.compile(
        r'Target="(/?(?:\.\./)*)(xl/media/|media/)?([^"/]+)"'  # absolute or relative targets
    )

    def retarget(match: re.Match[str]) -> str:
        prefix, folder, base = match.group(1), match.group(2) or "", match.group(3)
        name = "xl/media/" + base
        if folder and name in alias:
            return f'Target="{prefix}{folder}{alias[name].removeprefix("xl/media/")}"'
        return match.group(0)

    tmp = f"{os.fspath(path)}.share"
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as out:
        for info in infos:
            if info.filename in alias:
                continue
            blob = data[info.filename]
            if info.filename.endswith(".rels"):
                blob = pattern.sub(retarget, blob.decode("utf-8")).encode("utf-8")
            out.writestr(info, blob, compress_type=info.compress_type)
    os.replace(tmp, path)
    return len(alias)


def _natural(name: str) -> tuple:
    """``image2`` before ``image10``."""
    return tuple(int(t) if t.isdigit() else t for t in re.split(r"(\d+)", name))

"""The trial video: frames encoded in the background as they come, moved into place at the end."""

import cv2
import numpy as np

from clothlab.protocols.media import VideoRecorder


def _frame(k: int) -> np.ndarray:
    image = np.full((120, 160, 3), 200, dtype=np.uint8)
    cv2.circle(image, (20 + 8 * k, 60), 10, (40, 40, 220), -1)
    return image


def test_every_frame_reaches_the_file_in_order(tmp_path):
    video = VideoRecorder(every_s=0.1)
    for k in range(12):
        video._add(_frame(k))
    video._add(cv2.resize(_frame(12), (80, 60)))  # another size is scaled to the first one's
    assert video.write(tmp_path / "video.mp4") == tmp_path / "video.mp4"
    read = cv2.VideoCapture(str(tmp_path / "video.mp4"))
    frames = []
    while True:
        ok, image = read.read()
        if not ok:
            break
        frames.append(image)
    assert len(frames) == video.frame_count == 13
    assert frames[0].shape == (120, 160, 3)
    red = [int(np.argmax((f[:, :, 2].astype(int) - f[:, :, 0]).max(axis=0))) for f in frames[:12]]
    assert red == sorted(red) and red[-1] - red[0] > 60  # the dot moves right, frame by frame
    assert not list(tmp_path.glob("*.tmp*"))  # nothing left beside it
    assert not video._tmp.exists()  # nor in the temporary folder


def test_no_frame_writes_no_file(tmp_path):
    assert VideoRecorder().write(tmp_path / "video.mp4") is None
    assert not (tmp_path / "video.mp4").exists()

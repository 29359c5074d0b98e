#!/usr/bin/python3
"""Baseline for bench/detect.cpp: the same YOLO detection work done with OpenCV's Python binding
(Debian's python3-opencv) and numpy, on the graph `camruler model cut` writes (stock OpenCV 4.6
cannot run the exports whole). Letterbox as Ultralytics, forward of the three head outputs, DFL
decode of the candidates, class-offset NMS (cv2.dnn.NMSBoxesBatched is not in 4.6), map back.

usage: detect_baseline.py CUT_MODEL IMAGE SIZE REPEATS [NUM_CLASSES]
prints one JSON line: median (and min_) milliseconds per stage and the detections of the last run.
"""
import json
import sys
import time

import cv2
import numpy as np


def letterbox(img, size):
    h, w = img.shape[:2]
    r = min(size / h, size / w)
    nw, nh = int(round(w * r)), int(round(h * r))
    dw, dh = (size - nw) / 2, (size - nh) / 2
    if (w, h) != (nw, nh):
        img = cv2.resize(img, (nw, nh), interpolation=cv2.INTER_LINEAR)
    top, bottom = int(round(dh - 0.1)), int(round(dh + 0.1))
    left, right = int(round(dw - 0.1)), int(round(dw + 0.1))
    img = cv2.copyMakeBorder(img, top, bottom, left, right, cv2.BORDER_CONSTANT, value=(114, 114, 114))
    return img, r


def postprocess(outs, size, nc, shape, gain, conf=0.25, iou=0.7):
    boxes, scores, classes = [], [], []
    for o in outs:
        _, c, h, w = o.shape
        stride = size // h
        o = o[0].reshape(c, h * w)
        reg_max = (c - nc) // 4
        logits = o[4 * reg_max:]
        cls = logits.argmax(0)
        best = logits[cls, np.arange(h * w)]
        score = 1 / (1 + np.exp(-best))
        idx = np.nonzero(score > conf)[0]
        if len(idx) == 0:
            continue
        bins = o[:4 * reg_max, idx].reshape(4, reg_max, -1)
        bins = np.exp(bins - bins.max(1, keepdims=True))
        dist = (bins * np.arange(reg_max, dtype=np.float32)[None, :, None]).sum(1) / bins.sum(1)
        ax, ay = idx % w + 0.5, idx // w + 0.5
        x1, y1 = (ax - dist[0]) * stride, (ay - dist[1]) * stride
        x2, y2 = (ax + dist[2]) * stride, (ay + dist[3]) * stride
        boxes.append(np.stack([x1, y1, x2, y2], 1))
        scores.append(score[idx])
        classes.append(cls[idx])
    if not boxes:
        return []
    boxes, scores, classes = np.concatenate(boxes), np.concatenate(scores), np.concatenate(classes)
    offset = boxes + classes[:, None] * 7680.0
    xywh = np.concatenate([offset[:, :2], offset[:, 2:] - offset[:, :2]], 1)
    keep = cv2.dnn.NMSBoxes(xywh.tolist(), scores.tolist(), conf, iou)
    keep = np.array(keep).reshape(-1)[:300]
    pad_x = round((size - shape[1] * gain) / 2 - 0.1)
    pad_y = round((size - shape[0] * gain) / 2 - 0.1)
    out = boxes[keep].copy()
    out[:, [0, 2]] = np.clip((out[:, [0, 2]] - pad_x) / gain, 0, shape[1])
    out[:, [1, 3]] = np.clip((out[:, [1, 3]] - pad_y) / gain, 0, shape[0])
    return [(int(classes[k]), float(scores[k]), [round(float(v), 1) for v in b]) for k, b in zip(keep, out)]


def main():
    model, image, size, repeats = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
    nc = int(sys.argv[5]) if len(sys.argv) > 5 else 80
    net = cv2.dnn.readNetFromONNX(model)
    names = net.getUnconnectedOutLayersNames()
    img = cv2.imread(image)
    stages = {"preprocess_ms": [], "forward_ms": [], "postprocess_ms": [], "total_ms": []}
    for i in range(repeats + 1):
        t0 = time.perf_counter()
        boxed, gain = letterbox(img, size)
        blob = cv2.dnn.blobFromImage(boxed, 1 / 255.0, swapRB=True)
        t1 = time.perf_counter()
        net.setInput(blob)
        outs = net.forward(names)
        t2 = time.perf_counter()
        dets = postprocess(outs, size, nc, img.shape, gain)
        t3 = time.perf_counter()
        if i == 0:
            continue  # warm-up
        stages["preprocess_ms"].append((t1 - t0) * 1e3)
        stages["forward_ms"].append((t2 - t1) * 1e3)
        stages["postprocess_ms"].append((t3 - t2) * 1e3)
        stages["total_ms"].append((t3 - t0) * 1e3)
    result = {k: float(np.median(v)) for k, v in stages.items()}
    result.update({"min_" + k: float(np.min(v)) for k, v in stages.items()})
    result.update({"size": size, "repeats": repeats, "threads": cv2.getNumThreads(), "detections": dets})
    print(json.dumps(result))


if __name__ == "__main__":
    main()

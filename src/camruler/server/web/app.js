// camruler web app. Plain JavaScript, no build step, no dependencies.
//
// The server measures (POST /api/measure, docs/WEB_API.md) and returns the JSON of
// `camruler measure --json` (schema camruler.measure/1). Everything drawn here comes from that
// JSON: the sheet's corners, each object's contour in image pixels, the homography
// sheet_from_image (image px -> sheet mm) for the ruler, the outlines in sheet units for the SVG.
// Text from the server is only ever set with textContent, never parsed as HTML.
'use strict';

(() => {
  const SVG_NS = 'http://www.w3.org/2000/svg';
  const MM_PER_UNIT = { mm: 1, cm: 10, in: 25.4 };
  const DECIMALS = { mm: 1, cm: 2, in: 2 };

  const $ = (id) => document.getElementById(id);
  const ui = {
    dropZone: $('drop-zone'), fileInput: $('file-input'), cameraInput: $('camera-input'),
    fileName: $('file-name'), reference: $('reference'), customSize: $('custom-size'),
    customW: $('custom-w'), customH: $('custom-h'), discSize: $('disc-size'), discD: $('disc-d'), units: $('units'), method: $('method'),
    objectHeight: $('object-height'), detectorRow: $('detector-row'), detector: $('detector'),
    measureButton: $('measure-button'), message: $('message'), messageText: $('message-text'),
    messageHint: $('message-hint'), status: $('status'), serverInfo: $('server-info'),
    viewer: $('viewer'), stage: $('stage'), photo: $('photo'), overlay: $('overlay'),
    placeholder: $('viewer-placeholder'), tooltip: $('tooltip'), details: $('details'),
    table: $('objects-table'), notes: $('notes'), rulerButton: $('ruler-button'),
    rulerResult: $('ruler-result'), restoreButton: $('restore-button'),
    downloadCsv: $('download-csv'), downloadJson: $('download-json'),
    downloadImage: $('download-image'), downloadSvg: $('download-svg'),
    boxButton: $('box-button'), measureAnyway: $('measure-anyway-button'),
    fullResolution: $('full-resolution'),
  };
  const words = window.camrulerPageWords;

  const state = {
    health: null,
    file: null,
    photoUrl: null,
    report: null,        // last JSON from the server (also on a no-sheet failure)
    removed: new Set(),  // object ids the user removed from the results
    selected: null,      // selected object id
    // Points in image px; `drag` is the press in progress (a drag gives both points at once).
    ruler: { active: false, points: [], drag: null },
    requestSerial: 0,
    // Corrections the user makes to the next measurement (photo px), reset for a new photo:
    corners: null,       // the doubtful sheet's corners, draggable; sent with "Measure with this outline"
    sendCorners: false,
    boxes: [],           // boxes drawn around objects beside the sheet ("Box an object")
    box: { active: false, start: null, end: null },
    discAt: null,        // the coin clicked as the reference, among several
  };

  // ---------- small helpers ----------
  function el(tag, attrs = {}, text) {
    const node = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, v);
    if (text !== undefined) node.textContent = text;
    return node;
  }
  function svgEl(tag, attrs = {}, text) {
    const node = document.createElementNS(SVG_NS, tag);
    for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, String(v));
    if (text !== undefined) node.textContent = text;
    return node;
  }
  function units() { return (state.report && state.report.units) || ui.units.value; }
  function fmt(value, u = units()) {
    return Number.isFinite(value) ? value.toFixed(DECIMALS[u] ?? 2) : '–';
  }
  function fmtLen(value, u = units()) { return `${fmt(value, u)} ${u}`; }
  function fmtArea(value, u = units()) { return `${fmt(value, u)} ${u}²`; }
  function pointsAttr(points) { return points.map((p) => `${p[0]},${p[1]}`).join(' '); }
  function keptObjects() {
    return state.report ? state.report.objects.filter((o) => !state.removed.has(o.id)) : [];
  }
  // Only an accepted reference measures: a rejected candidate's homography is not a scale.
  function hasSheet() {
    return !!(state.report && !state.report.error && state.report.reference &&
              state.report.reference.sheet_from_image);
  }
  function applyHomography(h, p) {
    const w = h[2][0] * p[0] + h[2][1] * p[1] + h[2][2];
    return [(h[0][0] * p[0] + h[0][1] * p[1] + h[0][2]) / w,
            (h[1][0] * p[0] + h[1][1] * p[1] + h[1][2]) / w];
  }
  function baseName() {
    const name = (state.report && state.report.image && state.report.image.name) || 'photo';
    return name.replace(/\.[^.]*$/, '').replace(/[^A-Za-z0-9._-]+/g, '_') || 'photo';
  }
  function setStatus(stateName, text) {
    ui.status.dataset.state = stateName;
    ui.status.textContent = text;
    document.body.dataset.state = stateName;
  }
  function showMessage(text, hint = '') {
    ui.messageText.textContent = text ? text.charAt(0).toUpperCase() + text.slice(1) : '';
    ui.messageHint.textContent = hint;
    ui.message.hidden = false;
  }
  function clearMessage() { ui.message.hidden = true; ui.messageText.textContent = ''; ui.messageHint.textContent = ''; }
  // Only a detector names what an object is; a segmented or boxed outline has no class.
  function objectClass(o) { return o.source === 'detector' && o.label ? o.label : ''; }
  // A box or cylinder measured in 3D (the report's `solid`): its length, width and height; the
  // object's own figures are then its footprint on the sheet. Null for anything else.
  const SHAPE_NAMES = { box: 'box', cylinder_standing: 'standing cylinder', cylinder_lying: 'lying cylinder' };
  function solidOf(o) {
    const s = o.solid;
    return s && SHAPE_NAMES[s.shape] && s.height_measured && Number.isFinite(s.height) ? s : null;
  }
  function solidSize(s, u = units()) { return `${fmt(s.length, u)} × ${fmt(s.width, u)} × ${fmt(s.height, u)} ${u}`; }
  function objectFlags(o) {
    const flags = [];
    const solid = solidOf(o);
    if (solid) flags.push(`${SHAPE_NAMES[solid.shape]} ${solidSize(solid)}`);
    else if (o.has_height) flags.push(o.height_corrected ? 'height-corrected' : 'has height: footprint too large');
    if (o.overhangs_sheet) flags.push('overhangs the sheet');
    if (o.touches_image_border) flags.push('cut off by the photo edge');
    return flags;
  }

  // ---------- server info ----------
  async function loadHealth() {
    try {
      const res = await fetch('/api/health', { cache: 'no-store' });
      state.health = await res.json();
      const h = state.health;
      ui.serverInfo.textContent = `camruler ${h.version}` + (h.model ? ` · model ${h.model}` : '');
      ui.detectorRow.hidden = !h.model;
    } catch (e) {
      ui.serverInfo.textContent = 'server not reachable';
    }
  }
  function maxUploadBytes() {
    return (state.health && state.health.limits && state.health.limits.max_upload_bytes) || 50 * 1024 * 1024;
  }

  // ---------- choosing a photo ----------
  // Why a file cannot be measured, found before sending it; null when it may be a photo.
  function refuseFile(file) {
    const name = `“${file.name}”`;
    if (file.size === 0) return { text: `${name} is empty.`, hint: 'Choose a photo (JPEG, PNG or WebP).' };
    if (file.type && !file.type.startsWith('image/')) {
      return { text: `${name} is not a photo.`, hint: 'Choose a JPEG, PNG or WebP photo.' };
    }
    if (file.size > maxUploadBytes()) {
      const mb = Math.round(maxUploadBytes() / (1024 * 1024));
      return { text: `The photo is ${(file.size / 1048576).toFixed(1)} MB, over the limit of ${mb} MB.`,
               hint: 'Choose a smaller photo (most phones have a lower-resolution setting).' };
    }
    return null;
  }

  // Forgets the previous photo and everything measured on it, so that nothing of it stays on
  // screen whatever happens to the new file.
  function forgetPhoto() {
    state.requestSerial++;  // an answer still on its way is for the forgotten photo: dropped
    state.file = null;
    state.report = null;
    state.removed.clear();
    state.selected = null;
    state.ruler.points = [];
    state.ruler.drag = null;
    state.corners = null;
    state.sendCorners = false;
    state.boxes = [];
    state.discAt = null;
    if (state.photoUrl) URL.revokeObjectURL(state.photoUrl);
    state.photoUrl = null;
    ui.photo.removeAttribute('src');
    showPhoto(false);
    ui.measureButton.disabled = true;
    hideTooltip();
  }
  function showPhoto(shown, placeholder = 'Your photo appears here with the sheet and every object outlined.') {
    ui.photo.hidden = !shown;
    ui.placeholder.hidden = shown;
    ui.placeholder.textContent = placeholder;
    ui.viewer.classList.toggle('empty', !shown);
  }

  function chooseFile(file) {
    if (!file) return;
    clearMessage();
    forgetPhoto();
    ui.fileName.textContent = file.name;
    const refusal = refuseFile(file);
    if (refusal) {
      setStatus('error', 'Not measured.');
      showMessage(refusal.text, refusal.hint);
      render();
      return;
    }
    state.file = file;
    state.photoUrl = URL.createObjectURL(file);
    // Shown once it has loaded: a file that is no picture never shows a broken-image icon.
    ui.photo.src = state.photoUrl;
    ui.measureButton.disabled = false;
    render();
    measure();
  }

  function referenceValue() {
    if (ui.reference.value === 'disc') {
      const d = Number(ui.discD.value);
      if (!(d > 0)) return null;
      return state.discAt ? `disc:${d}@${Math.round(state.discAt[0])},${Math.round(state.discAt[1])}` : `disc:${d}`;
    }
    if (ui.reference.value !== 'custom') return ui.reference.value;
    const w = Number(ui.customW.value), h = Number(ui.customH.value);
    if (!(w > 0 && h > 0)) return null;
    return `${w}x${h}`;
  }

  // ---------- measuring ----------
  // `keepRemoved`: the same measurement in other units, so the objects the user removed stay
  // removed (the ruler's points, in photo pixels, are kept for every measurement of one photo).
  async function measure({ keepRemoved = false } = {}) {
    if (!state.file) return;
    const reference = referenceValue();
    if (!reference) {
      showMessage(ui.reference.value === 'disc' ? 'Enter the coin’s diameter in millimetres.'
                                                : 'Enter the reference size in millimetres.',
                  'Sizes must be positive numbers.');
      return;
    }
    clearMessage();
    const serial = ++state.requestSerial;
    const form = new FormData();
    form.append('image', state.file, state.file.name || 'photo.jpg');
    form.append('reference', reference);
    form.append('units', ui.units.value);
    form.append('method', ui.method.value);
    if (ui.objectHeight.value) form.append('object_height_mm', ui.objectHeight.value);
    if (ui.fullResolution.checked) form.append('full_resolution', '1');
    if (state.health && state.health.model) form.append('detector', ui.detector.value);
    if (state.sendCorners && state.corners) {
      form.append('corners', state.corners.map((p) => `${p[0].toFixed(1)},${p[1].toFixed(1)}`).join(';'));
    }
    if (state.boxes.length) {
      form.append('boxes', state.boxes.map((b) => b.map((v) => Math.round(v)).join(',')).join(';'));
    }
    setStatus('measuring', 'Measuring…');
    ui.measureButton.disabled = true;
    let res, body = null;
    try {
      res = await fetch('/api/measure', { method: 'POST', body: form });
      try { body = await res.json(); } catch (e) { body = null; }
    } catch (e) {
      if (serial !== state.requestSerial) return;
      ui.measureButton.disabled = false;
      setStatus('error', 'Could not reach the server.');
      showMessage('The camruler server did not answer.', 'Check that camruler serve is still running on the computer, then press Measure.');
      return;
    }
    if (serial !== state.requestSerial) return;  // a newer request replaced this one
    ui.measureButton.disabled = false;
    const error = body && body.error;
    if (res.ok && body && !error) {
      const ids = new Set(body.objects.map((o) => o.id));
      const removed = keepRemoved ? [...state.removed].filter((id) => ids.has(id)) : [];
      state.report = body;
      state.removed = new Set(removed);
      if (!ids.has(state.selected) || state.removed.has(state.selected)) state.selected = null;
      ui.measureAnyway.hidden = true;
      const n = body.objects.length;
      setStatus('done', n === 0 ? 'Sheet found, but no objects on it.'
                                : `${n} object${n === 1 ? '' : 's'} measured.`);
      if (n === 0) showMessage('No objects were found on the sheet.', 'Put the objects on the sheet, with some contrast to the paper.');
    } else {
      // A failed measurement still carries the photo's size and, when there was one, the
      // rejected sheet candidate: shown dashed so that the user sees what was found.
      state.report = body && body.schema ? body : null;
      state.selected = null;
      setStatus('error', 'No measurement.');
      showFailure(error, res.status);
    }
    render();
  }

  // Upload errors: the server could not read the file as a photo, so none is shown.
  const UNREADABLE_FILE_CODES = new Set(['empty_upload', 'unsupported_media_type', 'truncated_image', 'missing_image']);

  // A failed measurement in the page's own words, naming its controls (page_words.js).
  function showFailure(error, status) {
    const code = error && error.code;
    const ref = (state.report && state.report.reference) || {};
    const coin = ui.reference.value === 'disc';
    const candidate = !coin && !!ref.corners_px && Number(ref.confidence) > 0.05;
    state.corners = candidate && code === 'low_confidence' ? ref.corners_px.map((p) => [p[0], p[1]]) : null;
    const message = words.failure(error, {
      coin, candidate, confidence: ref.confidence, clickedCoin: !!state.discAt, status,
      fileName: state.file && state.file.name, maxMb: Math.round(maxUploadBytes() / 1048576),
    });
    if (UNREADABLE_FILE_CODES.has(code)) forgetPhoto();
    showMessage(message.text, message.hint);
    ui.measureAnyway.hidden = !state.corners;
  }

  // ---------- drawing ----------
  function imageSize() {
    if (state.report && state.report.image && state.report.image.width) {
      return [state.report.image.width, state.report.image.height];
    }
    return [ui.photo.naturalWidth || 1, ui.photo.naturalHeight || 1];
  }
  // Image px per screen px, so that labels keep a readable size on any screen.
  function pxPerScreenPx() {
    const shown = ui.photo.getBoundingClientRect().width;
    return shown > 0 ? imageSize()[0] / shown : 1;
  }

  function render() {
    renderOverlay();
    renderTable();
    renderDetails();
    renderNotes();
    renderRuler();
    const measured = !!(state.report && state.report.objects && !state.report.error);
    for (const b of [ui.downloadCsv, ui.downloadJson, ui.downloadImage, ui.downloadSvg]) b.disabled = !measured;
    ui.rulerButton.disabled = !hasSheet();
    if (!hasSheet() && state.ruler.active) setRuler(false);
    ui.boxButton.disabled = !hasSheet();
    if (!hasSheet() && state.box.active) setBoxMode(false);
    if (!state.corners) ui.measureAnyway.hidden = true;
    ui.restoreButton.hidden = state.removed.size === 0;
  }

  function renderOverlay() {
    const svg = ui.overlay;
    // Rebuilding the drawing must not lose the keyboard's place on an outline.
    const focused = document.activeElement && document.activeElement.closest &&
                    document.activeElement.closest('#overlay .object-outline');
    const focusedId = focused ? focused.dataset.id : null;
    svg.replaceChildren();
    const [w, h] = imageSize();
    svg.setAttribute('viewBox', `0 0 ${w} ${h}`);
    svg.setAttribute('preserveAspectRatio', 'none');
    if (!state.report || ui.photo.hidden) return;
    const scale = pxPerScreenPx();
    const ref = state.report.reference || {};
    if (ref.corners_px) {
      svg.appendChild(svgEl('polygon', {
        id: 'sheet-outline',
        class: 'sheet-outline' + (state.report.error ? ' rejected' : ''),
        points: pointsAttr(ref.corners_px),
        'aria-hidden': 'true',
      }));
    }
    if (state.report.error && state.corners) drawCornerHandles(svg, scale);
    if (state.report.error && state.report.error.code === 'ambiguous_reference') drawDiscChoices(svg);
    const objects = keptObjects();
    for (const o of objects) svg.appendChild(objectOutline(o));
    svg.appendChild(objectLabels(objects, scale, [w, h]));
    svg.appendChild(svgEl('g', { id: 'ruler-layer' }));
    if (focusedId !== null) {
      const again = svg.querySelector(`.object-outline[data-id="${focusedId}"]`);
      if (again) again.focus({ preventScroll: true });
    }
  }

  // An object's outline: hover or tap shows its figures; Tab reaches it, Enter or Space selects it.
  function objectOutline(o) {
    const u = units();
    const poly = svgEl('polygon', {
      class: 'object-outline' + (o.id === state.selected ? ' selected' : ''),
      points: pointsAttr(o.contour_px),
      'data-id': o.id,
      tabindex: 0,
      role: 'button',
      'aria-pressed': String(o.id === state.selected),
      'aria-label': `Object ${o.id}: ${fmt(o.length, u)} × ${fmt(o.width, u)} ${u}`,
    });
    poly.addEventListener('pointerenter', (e) => showTooltip(o, e));
    poly.addEventListener('pointermove', (e) => moveTooltip(e));
    poly.addEventListener('pointerleave', hideTooltip);
    poly.addEventListener('focus', () => {
      const r = poly.getBoundingClientRect();
      showTooltip(o, { clientX: r.right, clientY: r.top });
    });
    poly.addEventListener('blur', hideTooltip);
    poly.addEventListener('keydown', (e) => {
      if (e.key === 'Enter' || e.key === ' ') {
        e.preventDefault();
        select(o.id === state.selected ? null : o.id);
      } else if (e.key === 'Escape' && state.selected !== null) {
        select(null);
      }
    });
    poly.addEventListener('click', (e) => {
      if (state.ruler.active || state.box.active) return;  // the press is a ruler point or a box
      e.stopPropagation();
      select(o.id === state.selected ? null : o.id);
    });
    return poly;
  }

  // Labels "#id" over "length × width": each at its object when there is room, otherwise beside
  // it (above, below, left, right, with a leader line), never over another label and never past
  // the photo's edge. Sizes are in image px, so a label keeps 13 screen px on any screen.
  const measureCanvas = document.createElement('canvas').getContext('2d');
  function labelBox(lines, size) {
    measureCanvas.font = `700 ${size}px system-ui, sans-serif`;
    const width = Math.max(...lines.map((t) => measureCanvas.measureText(t).width)) + 0.6 * size;
    return [width, 2.5 * size];
  }
  function overlapArea(a, b) {
    const x = Math.min(a.x + a.w, b.x + b.w) - Math.max(a.x, b.x);
    const y = Math.min(a.y + a.h, b.y + b.h) - Math.max(a.y, b.y);
    return x > 0 && y > 0 ? x * y : 0;
  }
  function placeLabel(o, size, [w, h], placed) {
    const [lw, lh] = size;
    const [bx, by, bw, bh] = o.bbox_px || [o.center_px[0], o.center_px[1], 0, 0];
    const [cx, cy] = o.center_px;
    const gap = 0.15 * lh;
    const clamp = (x, y) => ({ x: Math.min(Math.max(x, 0), Math.max(0, w - lw)),
                               y: Math.min(Math.max(y, 0), Math.max(0, h - lh)), w: lw, h: lh });
    const candidates = [
      clamp(cx - lw / 2, cy - lh / 2),
      clamp(cx - lw / 2, by - lh - gap), clamp(cx - lw / 2, by + bh + gap),
      clamp(bx + bw + gap, cy - lh / 2), clamp(bx - lw - gap, cy - lh / 2),
      clamp(bx + bw + gap, by - lh - gap), clamp(bx - lw - gap, by - lh - gap),
      clamp(bx + bw + gap, by + bh + gap), clamp(bx - lw - gap, by + bh + gap),
    ];
    // Further out in steps of one label height, above and below, when the close places are taken.
    for (let k = 1; k <= 6; k++) {
      candidates.push(clamp(cx - lw / 2, by - lh - gap - k * lh), clamp(cx - lw / 2, by + bh + gap + k * lh));
    }
    let best = candidates[0], bestOverlap = Infinity;
    for (const c of candidates) {
      const overlap = placed.reduce((sum, p) => sum + overlapArea(c, p), 0);
      if (overlap < bestOverlap) { best = c; bestOverlap = overlap; }
      if (overlap === 0) break;
    }
    return best;
  }
  function objectLabels(objects, scale, imageWh) {
    const labels = svgEl('g', { class: 'labels', 'aria-hidden': 'true' });
    const u = units(), size = 13 * scale, placed = [];
    for (const o of objects) {
      const solid = solidOf(o);
      const lines = [`#${o.id}`, solid ? solidSize(solid, u) : `${fmt(o.length)} × ${fmt(o.width)} ${u}`];
      const at = placeLabel(o, labelBox(lines, size), imageWh, placed);
      placed.push(at);
      const x = at.x + at.w / 2, y = at.y + at.h / 2;
      if (Math.hypot(x - o.center_px[0], y - o.center_px[1]) > at.h) {
        labels.appendChild(svgEl('line', { class: 'label-leader', x1: o.center_px[0], y1: o.center_px[1],
                                          x2: x, y2: o.center_px[1] < y ? at.y : at.y + at.h }));
      }
      const text = svgEl('text', {
        class: 'object-label', x, y, 'text-anchor': 'middle', 'data-id': o.id,
        'dominant-baseline': 'middle', 'font-size': size, 'stroke-width': size * 0.25,
      });
      text.appendChild(svgEl('tspan', { x, y: y - 0.6 * size }, lines[0]));
      text.appendChild(svgEl('tspan', { x, y: y + 0.6 * size }, lines[1]));
      labels.appendChild(text);
    }
    return labels;
  }

  // The doubtful sheet's corners, to drag onto the sheet's real corners.
  function drawCornerHandles(svg, scale) {
    const outline = svg.querySelector('#sheet-outline');
    if (outline) outline.setAttribute('points', pointsAttr(state.corners));
    state.corners.forEach((p, i) => {
      const handle = svgEl('circle', { class: 'corner-handle', cx: p[0], cy: p[1], r: 12 * scale, 'data-corner': i });
      handle.addEventListener('pointerdown', (e) => {
        e.preventDefault();
        e.stopPropagation();
        handle.setPointerCapture(e.pointerId);
        const move = (ev) => {
          const q = imagePointFromEvent(ev);
          if (!q) return;
          state.corners[i] = q;
          handle.setAttribute('cx', q[0]);
          handle.setAttribute('cy', q[1]);
          if (outline) outline.setAttribute('points', pointsAttr(state.corners));
        };
        const up = () => { handle.removeEventListener('pointermove', move); handle.removeEventListener('pointerup', up); };
        handle.addEventListener('pointermove', move);
        handle.addEventListener('pointerup', up);
      });
      svg.appendChild(handle);
    });
  }

  const DRAG_SCREEN_PX = 6;  // a press that moves less than this is a click

  // Several coins: each one found is a circle to click (tap) as the reference, or to reach with
  // Tab and choose with Enter. The press is taken where it is released (see chooseDiscAt), not
  // from the circle's click: a phone moves a tap's click to the nearest element it finds
  // clickable, which for a coin a few screen pixels wide is the photo around it.
  function discChoices() {
    const error = state.report && state.report.error;
    return error && error.code === 'ambiguous_reference' ? state.report.reference.discs_found || [] : [];
  }
  function chooseDisc(d) {
    state.discAt = d.center_px;
    measure();
  }
  function drawDiscChoices(svg) {
    for (const [i, d] of discChoices().entries()) {
      const c = svgEl('circle', {
        class: 'disc-choice', cx: d.center_px[0], cy: d.center_px[1], r: d.diameter_px / 2,
        tabindex: '0', role: 'button', 'aria-label': `Coin ${i + 1}: make it the reference`,
      });
      c.addEventListener('keydown', (e) => {
        if (e.key !== 'Enter' && e.key !== ' ') return;
        e.preventDefault();
        chooseDisc(d);
      });
      svg.appendChild(c);
    }
  }
  // The coin under a press released at `e`, or the nearest one within a fingertip of it.
  const FINGERTIP_SCREEN_PX = 20;
  function discAtEvent(e) {
    const p = imagePointFromEvent(e);
    if (!p) return null;
    const reach = FINGERTIP_SCREEN_PX * pxPerScreenPx();
    let best = null, bestGap = Infinity;
    for (const d of discChoices()) {
      const gap = Math.hypot(p[0] - d.center_px[0], p[1] - d.center_px[1]) - d.diameter_px / 2;
      if (gap <= Math.max(0, reach - d.diameter_px / 2) && gap < bestGap) { best = d; bestGap = gap; }
    }
    return best;
  }
  let discPress = null;  // where a press began, so that a drag (a scroll) chooses nothing
  ui.overlay.addEventListener('pointerdown', (e) => {
    discPress = discChoices().length && e.button <= 0 ? [e.clientX, e.clientY] : null;
  });
  ui.overlay.addEventListener('pointerup', (e) => {
    const start = discPress;
    discPress = null;
    if (!start || state.ruler.active || state.box.active) return;
    if (Math.hypot(e.clientX - start[0], e.clientY - start[1]) >= DRAG_SCREEN_PX) return;
    const d = discAtEvent(e);
    if (d) chooseDisc(d);
  });

  function figureList(o) {
    const u = units();
    const rows = [
      ['Length', fmtLen(o.length, u)], ['Width', fmtLen(o.width, u)],
      ['Extent X', fmtLen(o.extent_x, u)], ['Extent Y', fmtLen(o.extent_y, u)],
      ['Diagonal', fmtLen(o.diagonal, u)], ['Area', fmtArea(o.area, u)],
      ['Max Feret', fmtLen(o.max_feret, u)], ['Uncertainty', `± ${fmtLen(o.uncertainty, u)}`],
      ['On sheet at', `(${fmt(o.center_sheet[0], u)}, ${fmt(o.center_sheet[1], u)}) ${u}`],
    ];
    const solid = solidOf(o);
    if (solid) rows.unshift(['Shape', SHAPE_NAMES[solid.shape]], ['L × W × H', solidSize(solid, u)]);
    if (objectClass(o)) rows.push(['Class', `${objectClass(o)} (score ${Number(o.score).toFixed(2)})`]);
    const flags = objectFlags(o);
    if (flags.length) rows.push(['Notes', flags.join('; ')]);
    const dl = el('dl');
    for (const [k, v] of rows) { dl.appendChild(el('dt', {}, k)); dl.appendChild(el('dd', {}, v)); }
    return dl;
  }

  function showTooltip(o, e) {
    if (state.ruler.active) return;
    ui.tooltip.replaceChildren(el('strong', {}, `Object #${o.id}`), figureList(o));
    ui.tooltip.hidden = false;
    moveTooltip(e);
  }
  function moveTooltip(e) {
    if (ui.tooltip.hidden) return;
    const pad = 14, box = ui.tooltip.getBoundingClientRect();
    let x = e.clientX + pad, y = e.clientY + pad;
    if (x + box.width > window.innerWidth) x = e.clientX - box.width - pad;
    if (y + box.height > window.innerHeight) y = e.clientY - box.height - pad;
    ui.tooltip.style.left = `${Math.max(0, x)}px`;
    ui.tooltip.style.top = `${Math.max(0, y)}px`;
  }
  function hideTooltip() { ui.tooltip.hidden = true; }

  function renderTable() {
    const tbody = ui.table.tBodies[0];
    tbody.replaceChildren();
    const objects = keptObjects();
    ui.table.hidden = !(state.report && !state.report.error && state.report.objects.length);
    const u = units();
    ui.table.classList.toggle('no-classes', !objects.some(objectClass));
    const heading = { label: 'Object', length: `Length (${u})`, width: `Width (${u})`, diagonal: `Diagonal (${u})`,
                      area: `Area (${u}²)`, uncertainty: `± (${u})`, notes: 'Notes' };
    for (const o of objects) {
      const tr = el('tr', { 'data-id': o.id, 'data-center-px': `${o.center_px[0]},${o.center_px[1]}`,
                            'data-source': o.source || 'segmented' });
      if (o.id === state.selected) tr.classList.add('selected');
      const cells = [
        ['id', `#${o.id}`], ['label', objectClass(o)], ['length', fmt(o.length, u)],
        ['width', fmt(o.width, u)], ['diagonal', fmt(o.diagonal, u)], ['area', fmt(o.area, u)],
        ['uncertainty', `± ${fmt(o.uncertainty, u)}`], ['notes', objectFlags(o).join('; ')],
      ];
      for (const [field, text] of cells) {
        // data-label heads each figure when the rows are laid out as cards (narrow screens).
        const td = el('td', { 'data-field': field, 'data-label': heading[field] || '' }, text);
        if (['length', 'width', 'diagonal', 'uncertainty'].includes(field)) td.title = u;
        if (field === 'area') td.title = `${u}²`;
        if (['length', 'width', 'diagonal', 'area', 'uncertainty'].includes(field)) {
          td.dataset.value = String(field === 'uncertainty' ? o.uncertainty : o[field]);
        }
        tr.appendChild(td);
      }
      const removeCell = el('td', { 'data-field': 'remove' });
      const remove = el('button', { class: 'remove', type: 'button', 'aria-label': `Remove object ${o.id}`,
                                    title: 'Remove from the results' }, '×');
      remove.addEventListener('click', (e) => { e.stopPropagation(); removeObject(o.id); });
      removeCell.appendChild(remove);
      tr.appendChild(removeCell);
      tr.addEventListener('click', () => select(o.id === state.selected ? null : o.id));
      tbody.appendChild(tr);
    }
    // Units in the header.
    const heads = ui.table.tHead.rows[0].cells;
    heads[2].textContent = `Length (${u})`;
    heads[3].textContent = `Width (${u})`;
    heads[4].textContent = `Diagonal (${u})`;
    heads[5].textContent = `Area (${u}²)`;
    heads[6].textContent = `± (${u})`;
  }

  function renderDetails() {
    const o = keptObjects().find((x) => x.id === state.selected);
    if (!o) { ui.details.hidden = true; ui.details.replaceChildren(); return; }
    ui.details.replaceChildren(el('h3', {}, `Object #${o.id}`), figureList(o));
    ui.details.hidden = false;
  }

  function renderNotes() {
    ui.notes.replaceChildren();
    if (!state.report || !Array.isArray(state.report.notes)) return;
    for (const n of state.report.notes) ui.notes.appendChild(el('li', {}, words.note(n)));
    const ref = state.report.reference;
    if (ref && ref.confidence !== undefined && !state.report.error) {
      const what = ref.shape === 'disc' ? `Coin of ${ref.short_mm} mm` : `Reference ${ref.type}`;
      ui.notes.appendChild(el('li', {}, `${what} found with confidence ${Number(ref.confidence).toFixed(2)}` +
        (ref.perspective_corrected ? ', perspective corrected.' : '.')));
    }
  }

  function select(id) {
    state.selected = id;
    render();
  }

  function removeObject(id) {
    state.removed.add(id);
    if (state.selected === id) state.selected = null;
    hideTooltip();
    render();
    setStatus('done', `${keptObjects().length} object(s) kept, ${state.removed.size} removed.`);
  }

  // ---------- ruler ----------
  function setRuler(active) {
    state.ruler.active = active;
    state.ruler.points = [];
    state.ruler.drag = null;
    ui.rulerButton.setAttribute('aria-pressed', String(active));
    ui.overlay.classList.toggle('ruler-mode', active);
    hideTooltip();
    renderRuler();
  }

  function imagePointFromEvent(e) {
    const ctm = ui.overlay.getScreenCTM();
    if (!ctm) return null;
    const p = new DOMPoint(e.clientX, e.clientY).matrixTransform(ctm.inverse());
    return [p.x, p.y];
  }

  function rulerDistanceMm() {
    const pts = state.ruler.points;
    if (pts.length !== 2 || !hasSheet()) return null;
    const h = state.report.reference.sheet_from_image;
    const a = applyHomography(h, pts[0]), b = applyHomography(h, pts[1]);
    return Math.hypot(a[0] - b[0], a[1] - b[1]);
  }

  function renderRuler() {
    const layer = ui.overlay.querySelector('#ruler-layer');
    if (layer) layer.replaceChildren();
    const pts = state.ruler.points;
    const mm = rulerDistanceMm();
    if (!state.ruler.active) {
      ui.rulerResult.textContent = '';
      delete ui.rulerResult.dataset.mm;
    } else if (mm === null) {
      ui.rulerResult.textContent = pts.length === 0 ? 'Click two points, or drag between them.' : 'Click the second point.';
      delete ui.rulerResult.dataset.mm;
    } else {
      const u = units();
      ui.rulerResult.textContent = `Distance on the sheet: ${fmtLen(mm / MM_PER_UNIT[u], u)}`;
      ui.rulerResult.dataset.mm = mm.toFixed(3);
    }
    if (!layer || !state.ruler.active) return;
    const scale = pxPerScreenPx();
    if (pts.length === 2) {
      layer.appendChild(svgEl('line', { class: 'ruler-line', x1: pts[0][0], y1: pts[0][1], x2: pts[1][0], y2: pts[1][1] }));
    }
    for (const p of pts) layer.appendChild(svgEl('circle', { class: 'ruler-point', cx: p[0], cy: p[1], r: 5 * scale }));
    if (mm !== null) {
      const u = units(), size = 14 * scale;
      layer.appendChild(svgEl('text', {
        class: 'ruler-label', x: (pts[0][0] + pts[1][0]) / 2, y: (pts[0][1] + pts[1][1]) / 2 - size,
        'text-anchor': 'middle', 'font-size': size, 'stroke-width': size * 0.3,
      }, fmtLen(mm / MM_PER_UNIT[u], u)));
    }
  }

  // ---------- boxes around objects beside the sheet ----------
  function setBoxMode(active) {
    state.box = { active, start: null, end: null };
    ui.boxButton.setAttribute('aria-pressed', String(active));
    ui.overlay.classList.toggle('box-mode', active);
    if (active && state.ruler.active) setRuler(false);
    renderBoxDraft();
  }
  function renderBoxDraft() {
    const old = ui.overlay.querySelector('#box-draft');
    if (old) old.remove();
    const { start, end } = state.box;
    if (!start || !end) return;
    ui.overlay.appendChild(svgEl('rect', {
      id: 'box-draft', class: 'box-draft', x: Math.min(start[0], end[0]), y: Math.min(start[1], end[1]),
      width: Math.abs(end[0] - start[0]), height: Math.abs(end[1] - start[1]),
    }));
  }
  ui.overlay.addEventListener('pointerdown', (e) => {
    if (!state.box.active) return;
    e.preventDefault();
    ui.overlay.setPointerCapture(e.pointerId);
    state.box.start = state.box.end = imagePointFromEvent(e);
  });
  ui.overlay.addEventListener('pointermove', (e) => {
    if (!state.box.active || !state.box.start) return;
    state.box.end = imagePointFromEvent(e);
    renderBoxDraft();
  });
  ui.overlay.addEventListener('pointerup', (e) => {
    if (!state.box.active || !state.box.start) return;
    const a = state.box.start, b = imagePointFromEvent(e) || state.box.end;
    const box = [Math.min(a[0], b[0]), Math.min(a[1], b[1]), Math.abs(b[0] - a[0]), Math.abs(b[1] - a[1])];
    setBoxMode(false);
    if (box[2] >= 8 && box[3] >= 8) {
      state.boxes.push(box);
      measure();
    }
  });
  ui.boxButton.addEventListener('click', () => setBoxMode(!state.box.active));
  ui.measureAnyway.addEventListener('click', () => {
    if (!state.corners) return;
    state.sendCorners = true;
    measure();
  });

  // The ruler takes two clicks (taps), or one drag from the first point to the second.
  ui.overlay.addEventListener('pointerdown', (e) => {
    if (!state.ruler.active || state.box.active || e.button > 0) return;
    const p = imagePointFromEvent(e);
    if (!p) return;
    e.preventDefault();
    ui.overlay.setPointerCapture(e.pointerId);
    state.ruler.drag = { start: p, screen: [e.clientX, e.clientY], moved: false,
                         before: state.ruler.points.length === 1 ? state.ruler.points.slice() : [] };
  });
  ui.overlay.addEventListener('pointermove', (e) => {
    const drag = state.ruler.drag;
    if (!state.ruler.active || !drag) return;
    if (!drag.moved && Math.hypot(e.clientX - drag.screen[0], e.clientY - drag.screen[1]) < DRAG_SCREEN_PX) return;
    const p = imagePointFromEvent(e);
    if (!p) return;
    drag.moved = true;
    state.ruler.points = [drag.start, p];
    renderRuler();
  });
  const endRulerPress = (e, cancelled) => {
    const drag = state.ruler.drag;
    if (!state.ruler.active || !drag) return;
    state.ruler.drag = null;
    const p = imagePointFromEvent(e) || drag.start;
    if (drag.moved) {
      state.ruler.points = [drag.start, p];
    } else if (!cancelled) {
      state.ruler.points = drag.before.length === 1 ? [drag.before[0], drag.start] : [drag.start];
    }
    renderRuler();
  };
  ui.overlay.addEventListener('pointerup', (e) => endRulerPress(e, false));
  ui.overlay.addEventListener('pointercancel', (e) => endRulerPress(e, true));
  ui.overlay.addEventListener('click', () => {
    if (state.box.active || state.ruler.active) return;
    if (state.selected !== null) select(null);
  });
  ui.rulerButton.addEventListener('click', () => setRuler(!state.ruler.active));

  // ---------- downloads (all made here, from the JSON and the photo) ----------
  function download(blob, name) {
    const url = URL.createObjectURL(blob);
    const a = el('a', { href: url, download: name });
    document.body.appendChild(a);
    a.click();
    a.remove();
    setTimeout(() => URL.revokeObjectURL(url), 10000);
  }

  function csvCell(v) {
    const s = String(v);
    return /[",\n\r]/.test(s) ? `"${s.replace(/"/g, '""')}"` : s;
  }

  function solidCells(o, n) {
    const solid = solidOf(o);
    return solid ? [solid.shape, n(solid.length), n(solid.width), n(solid.height)] : ['', '', '', ''];
  }

  // Figures rounded as the table shows them (the JSON download keeps the server's precision).
  function makeCsv() {
    const u = units();
    const n = (v) => fmt(v, u);
    const header = ['image', 'id', 'class', `length_${u}`, `width_${u}`, `extent_x_${u}`, `extent_y_${u}`,
                    `diagonal_${u}`, `area_${u}2`, `max_feret_${u}`, `uncertainty_${u}`,
                    `center_x_${u}`, `center_y_${u}`, 'has_height', 'height_corrected',
                    'overhangs_sheet', 'touches_image_border', 'score',
                    'shape', `solid_length_${u}`, `solid_width_${u}`, `solid_height_${u}`];
    const lines = [header.join(',')];
    for (const o of keptObjects()) {
      lines.push([state.report.image.name, o.id, objectClass(o), n(o.length), n(o.width), n(o.extent_x), n(o.extent_y),
                  n(o.diagonal), n(o.area), n(o.max_feret), n(o.uncertainty), n(o.center_sheet[0]), n(o.center_sheet[1]),
                  o.has_height, o.height_corrected, o.overhangs_sheet, o.touches_image_border, Number(o.score).toFixed(3),
                  ...solidCells(o, n)]
        .map(csvCell).join(','));
    }
    return lines.join('\n') + '\n';
  }

  function makeJson() {
    const report = { ...state.report, objects: keptObjects() };
    if (state.removed.size) report.removed_object_ids = [...state.removed].sort((a, b) => a - b);
    return JSON.stringify(report, null, 2) + '\n';
  }

  // Outlines at true scale: 1 user unit = 1 mm, the sheet as a rectangle from (0,0).
  function makeSvg() {
    const r = state.report, ref = r.reference, k = MM_PER_UNIT[r.units];
    const w = ref.short_mm, h = ref.long_mm, u = r.units;
    const doc = document.implementation.createDocument(SVG_NS, 'svg', null);
    const root = doc.documentElement;
    const margin = 10;
    let minX = -margin, minY = -margin, maxX = w + margin, maxY = h + margin;
    for (const o of keptObjects()) for (const p of o.outline_sheet) {
      minX = Math.min(minX, p[0] * k - margin); minY = Math.min(minY, p[1] * k - margin);
      maxX = Math.max(maxX, p[0] * k + margin); maxY = Math.max(maxY, p[1] * k + margin);
    }
    const attrs = { width: `${(maxX - minX).toFixed(2)}mm`, height: `${(maxY - minY).toFixed(2)}mm`,
                    viewBox: `${minX.toFixed(2)} ${minY.toFixed(2)} ${(maxX - minX).toFixed(2)} ${(maxY - minY).toFixed(2)}` };
    for (const [a, v] of Object.entries(attrs)) root.setAttribute(a, v);
    const add = (parent, tag, at, text) => {
      const n = doc.createElementNS(SVG_NS, tag);
      for (const [a, v] of Object.entries(at)) n.setAttribute(a, String(v));
      if (text !== undefined) n.textContent = text;
      parent.appendChild(n);
      return n;
    };
    add(root, 'title', {}, `camruler outlines of ${r.image.name} (1 unit = 1 mm, sheet ${ref.type})`);
    add(root, 'rect', { x: 0, y: 0, width: w, height: h, fill: 'none', stroke: '#12b886', 'stroke-width': 0.5, id: 'sheet' });
    for (const o of keptObjects()) {
      const g = add(root, 'g', { id: `object-${o.id}` });
      add(g, 'polygon', { points: o.outline_sheet.map((p) => `${(p[0] * k).toFixed(3)},${(p[1] * k).toFixed(3)}`).join(' '),
                          fill: 'none', stroke: '#f76707', 'stroke-width': 0.4 });
      add(g, 'text', { x: (o.center_sheet[0] * k).toFixed(2), y: (o.center_sheet[1] * k).toFixed(2), 'font-size': 4,
                       'text-anchor': 'middle', 'font-family': 'sans-serif' },
          `#${o.id} ${fmt(o.length, u)} × ${fmt(o.width, u)} ${u}`);
    }
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + new XMLSerializer().serializeToString(root) + '\n';
  }

  function makeAnnotatedImage() {
    return new Promise((resolve, reject) => {
      const [w, h] = imageSize();
      const canvas = el('canvas');
      canvas.width = w;
      canvas.height = h;
      const ctx = canvas.getContext('2d');
      ctx.drawImage(ui.photo, 0, 0, w, h);
      const line = Math.max(2, Math.round(Math.max(w, h) / 600));
      const font = Math.max(12, Math.round(Math.max(w, h) / 70));
      const ref = state.report.reference;
      const path = (pts) => { ctx.beginPath(); pts.forEach((p, i) => (i ? ctx.lineTo(p[0], p[1]) : ctx.moveTo(p[0], p[1]))); ctx.closePath(); };
      if (ref.corners_px) { ctx.strokeStyle = '#12b886'; ctx.lineWidth = line * 1.5; path(ref.corners_px); ctx.stroke(); }
      ctx.font = `bold ${font}px sans-serif`;
      ctx.textAlign = 'center';
      ctx.textBaseline = 'middle';
      ctx.lineJoin = 'round';
      for (const o of keptObjects()) {
        ctx.strokeStyle = '#f76707'; ctx.lineWidth = line; path(o.contour_px); ctx.stroke();
        const solid = solidOf(o);
        const label = `#${o.id} ${solid ? solidSize(solid) : `${fmt(o.length)} × ${fmt(o.width)} ${units()}`}`;
        ctx.lineWidth = font * 0.25; ctx.strokeStyle = 'rgba(0,0,0,0.8)'; ctx.fillStyle = '#fff';
        ctx.strokeText(label, o.center_px[0], o.center_px[1]);
        ctx.fillText(label, o.center_px[0], o.center_px[1]);
      }
      canvas.toBlob((blob) => (blob ? resolve(blob) : reject(new Error('canvas export failed'))), 'image/jpeg', 0.92);
    });
  }

  ui.downloadCsv.addEventListener('click', () => download(new Blob([makeCsv()], { type: 'text/csv' }), `${baseName()}_camruler.csv`));
  ui.downloadJson.addEventListener('click', () => download(new Blob([makeJson()], { type: 'application/json' }), `${baseName()}_camruler.json`));
  ui.downloadSvg.addEventListener('click', () => download(new Blob([makeSvg()], { type: 'image/svg+xml' }), `${baseName()}_outlines.svg`));
  ui.downloadImage.addEventListener('click', async () => {
    try {
      download(await makeAnnotatedImage(), `${baseName()}_annotated.jpg`);
    } catch (e) {
      showMessage('The annotated image could not be made in this browser.', 'Download the CSV or SVG instead.');
    }
  });
  ui.restoreButton.addEventListener('click', () => { state.removed.clear(); render(); });

  // ---------- input wiring ----------
  ui.fileInput.addEventListener('change', () => { chooseFile(ui.fileInput.files[0]); ui.fileInput.value = ''; });
  ui.cameraInput.addEventListener('change', () => { chooseFile(ui.cameraInput.files[0]); ui.cameraInput.value = ''; });
  ui.measureButton.addEventListener('click', () => measure());
  ui.reference.addEventListener('change', () => {
    state.discAt = null;
    ui.customSize.hidden = ui.reference.value !== 'custom';
    ui.discSize.hidden = ui.reference.value !== 'disc';
    measure();
  });
  for (const input of [ui.customW, ui.customH, ui.discD, ui.method, ui.objectHeight, ui.detector, ui.fullResolution]) {
    input.addEventListener('change', () => measure());
  }
  // Other units are the same measurement: what was removed stays removed, the ruler is converted.
  ui.units.addEventListener('change', () => measure({ keepRemoved: true }));
  // Dropping anywhere on the page works; the drop zone shows where.
  let dragDepth = 0;
  document.addEventListener('dragenter', (e) => { e.preventDefault(); dragDepth++; ui.dropZone.classList.add('dragging'); });
  document.addEventListener('dragleave', () => { if (--dragDepth <= 0) { dragDepth = 0; ui.dropZone.classList.remove('dragging'); } });
  document.addEventListener('dragover', (e) => e.preventDefault());
  document.addEventListener('drop', (e) => {
    e.preventDefault();
    dragDepth = 0;
    ui.dropZone.classList.remove('dragging');
    const file = e.dataTransfer && e.dataTransfer.files && e.dataTransfer.files[0];
    if (file) chooseFile(file);
  });
  ui.dropZone.addEventListener('keydown', (e) => {
    if (e.key === 'Enter' || e.key === ' ') { e.preventDefault(); ui.fileInput.click(); }
  });
  ui.photo.addEventListener('load', () => { showPhoto(true); render(); });
  ui.photo.addEventListener('error', () => {
    if (!ui.photo.getAttribute('src')) return;
    showPhoto(false, 'This file cannot be shown as a photo.');
    render();
  });
  window.addEventListener('resize', () => { renderOverlay(); renderRuler(); });

  setStatus('idle', 'Choose a photo to start.');
  loadHealth();
})();

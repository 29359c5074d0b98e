// A screenshot for the docs in fewer bytes: the PNG is decoded, its colours reduced to a palette
// of at most 256 by median cut, and written again as an indexed PNG (no dithering, which would
// cost more bytes than it gains on a page of flat colours and one photo). Also the PNG chunk
// writer of the test's own images. Node only, no package.
import fs from 'node:fs';
import zlib from 'node:zlib';

export const SIGNATURE = Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]);

const CRC_TABLE = Array.from({ length: 256 }, (_, n) => {
  let c = n;
  for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
  return c >>> 0;
});
function crc32(buf) {
  let c = 0xffffffff;
  for (const b of buf) c = CRC_TABLE[(c ^ b) & 0xff] ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
}
export function chunk(type, data) {
  const len = Buffer.alloc(4);
  len.writeUInt32BE(data.length);
  const body = Buffer.concat([Buffer.from(type), data]);
  const crc = Buffer.alloc(4);
  crc.writeUInt32BE(crc32(body));
  return Buffer.concat([len, body, crc]);
}

// 8-bit RGB or RGBA, not interlaced (what Chromium's screenshots are): { width, height, rgb }.
export function decodePng(buf) {
  if (!buf.subarray(0, 8).equals(SIGNATURE)) throw new Error('not a PNG');
  let pos = 8, width = 0, height = 0, channels = 0;
  const idat = [];
  while (pos < buf.length) {
    const len = buf.readUInt32BE(pos), type = buf.toString('latin1', pos + 4, pos + 8);
    const data = buf.subarray(pos + 8, pos + 8 + len);
    if (type === 'IHDR') {
      width = data.readUInt32BE(0);
      height = data.readUInt32BE(4);
      const [depth, colour, , , interlace] = data.subarray(8, 13);
      channels = { 2: 3, 6: 4 }[colour];
      if (depth !== 8 || !channels || interlace) throw new Error('only 8-bit RGB(A) PNGs, not interlaced');
    } else if (type === 'IDAT') {
      idat.push(data);
    }
    pos += 12 + len;
  }
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const stride = width * channels;
  const pixels = Buffer.alloc(stride * height);
  for (let y = 0; y < height; y++) {
    const filter = raw[y * (stride + 1)];
    const line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let x = 0; x < stride; x++) {
      const a = x >= channels ? pixels[y * stride + x - channels] : 0;
      const b = y > 0 ? pixels[(y - 1) * stride + x] : 0;
      const c = x >= channels && y > 0 ? pixels[(y - 1) * stride + x - channels] : 0;
      const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
      const predictor = [0, a, b, (a + b) >> 1, pa <= pb && pa <= pc ? a : pb <= pc ? b : c][filter];
      pixels[y * stride + x] = (line[x] + predictor) & 0xff;
    }
  }
  const rgb = Buffer.alloc(width * height * 3);
  for (let i = 0; i < width * height; i++) pixels.copy(rgb, i * 3, i * channels, i * channels + 3);
  return { width, height, rgb };
}

// Median cut over the colours at 5 bits a channel, weighted by how often each occurs.
function palette(rgb, size) {
  const buckets = new Map();  // per 5-bit colour: its count and its pixels' 8-bit sums
  for (let i = 0; i < rgb.length; i += 3) {
    const key = ((rgb[i] >> 3) << 10) | ((rgb[i + 1] >> 3) << 5) | (rgb[i + 2] >> 3);
    let e = buckets.get(key);
    if (!e) buckets.set(key, (e = { c: [(key >> 10) & 31, (key >> 5) & 31, key & 31], n: 0, sum: [0, 0, 0] }));
    e.n++;
    for (let k = 0; k < 3; k++) e.sum[k] += rgb[i + k];
  }
  const colours = [...buckets.values()];
  let boxes = [colours];
  while (boxes.length < size) {
    const splittable = boxes.filter((b) => b.length > 1);
    if (!splittable.length) break;
    // The box with the most pixels times its widest channel's range.
    const score = (b) => {
      const range = [0, 1, 2].map((k) => Math.max(...b.map((e) => e.c[k])) - Math.min(...b.map((e) => e.c[k])));
      return { range, value: Math.max(...range) * b.reduce((s, e) => s + e.n, 0) };
    };
    const scored = splittable.map((b) => ({ b, ...score(b) })).sort((x, y) => y.value - x.value)[0];
    if (scored.value === 0) break;
    const k = scored.range.indexOf(Math.max(...scored.range));
    const sorted = scored.b.slice().sort((x, y) => x.c[k] - y.c[k]);
    const half = sorted.reduce((s, e) => s + e.n, 0) / 2;
    let cut = 0;
    for (let acc = 0; cut < sorted.length - 1 && acc + sorted[cut].n <= half; cut++) acc += sorted[cut].n;
    cut = Math.min(Math.max(cut, 1), sorted.length - 1);
    boxes = boxes.filter((b) => b !== scored.b).concat([sorted.slice(0, cut), sorted.slice(cut)]);
  }
  // Each entry: the mean of its box's pixels.
  return boxes.map((b) => {
    const n = b.reduce((s, e) => s + e.n, 0);
    return [0, 1, 2].map((k) => Math.round(b.reduce((s, e) => s + e.sum[k], 0) / n));
  });
}

// Writes `png` (a file) again as an indexed PNG of at most `colours` colours at `out`.
export function writePalettePng(png, out, colours = 256) {
  const { width, height, rgb } = decodePng(fs.readFileSync(png));
  const table = palette(rgb, colours);
  const nearest = new Map();
  const indexOf = (r, g, b) => {
    const key = ((r >> 3) << 10) | ((g >> 3) << 5) | (b >> 3);
    let i = nearest.get(key);
    if (i === undefined) {
      let best = Infinity;
      table.forEach(([pr, pg, pb], j) => {
        const d = (pr - r) ** 2 + (pg - g) ** 2 + (pb - b) ** 2;
        if (d < best) { best = d; i = j; }
      });
      nearest.set(key, i);
    }
    return i;
  };
  const raw = Buffer.alloc((width + 1) * height);
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      const p = (y * width + x) * 3;
      raw[y * (width + 1) + 1 + x] = indexOf(rgb[p], rgb[p + 1], rgb[p + 2]);
    }
  }
  const ihdr = Buffer.alloc(13);
  ihdr.writeUInt32BE(width, 0);
  ihdr.writeUInt32BE(height, 4);
  ihdr[8] = 8; ihdr[9] = 3;  // 8-bit palette indices
  const plte = Buffer.from(table.flat());
  fs.writeFileSync(out, Buffer.concat([SIGNATURE, chunk('IHDR', ihdr), chunk('PLTE', plte),
    chunk('IDAT', zlib.deflateSync(raw, { level: 9 })), chunk('IEND', Buffer.alloc(0))]));
}

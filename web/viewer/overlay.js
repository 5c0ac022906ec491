// What is drawn over the map: the runs' paths (grid path solid, smoothed dashed, the colony
// player's best path so far) and the pheromone field of the player's frame as a heat overlay.
import {HEAT_RGB, S} from './state.js';
import {cellToCanvas} from './view.js';

let heatCache = {key: null, canvas: null};

// A new map: the cached heat picture belongs to the old one.
export function resetHeat() {
    heatCache = {key: null, canvas: null};
}

function polyline(ctx, pts, color, width, dash) {
    if (!pts || !pts.length) return;
    ctx.beginPath();
    pts.forEach(([x, y], i) => {
        const [px, py] = cellToCanvas(x, y);
        if (i)
            ctx.lineTo(px, py);
        else
            ctx.moveTo(px, py);
    });
    if (pts.length === 1) {
        const [px, py] = cellToCanvas(pts[0][0], pts[0][1]);
        ctx.lineTo(px + 0.01, py);
    }
    ctx.strokeStyle = color;
    ctx.lineWidth = width;
    ctx.lineJoin = 'round';
    ctx.lineCap = 'round';
    ctx.setLineDash(dash || []);
    ctx.stroke();
    ctx.setLineDash([]);
}

// The colour range of a field: its smallest and largest value over the cells with pheromone
// (value > 0: blocked cells, cells no ant reaches and cells without an edge of the colony have
// none). From 0, a field that stays within a few percent of tau0 (saco-paper's) would look flat.
export function heatRange(ph) {
    let lo = Infinity, hi = -Infinity;
    for (const v of ph.values) {
        if (!(v > 0)) continue;
        if (v < lo) lo = v;
        if (v > hi) hi = v;
    }
    return Number.isFinite(lo) ? {lo, hi} : null;
}

// The legend's words for a field: its colour range, with enough digits to tell lo from hi.
export function heatLegend(ph) {
    const range = ph ? heatRange(ph) : null;
    if (!range) return 'pheromone';
    const span = range.hi - range.lo;
    const digits = span > 0 ? Math.min(6, Math.max(2, Math.ceil(-Math.log10(span)) + 1)) : 2;
    if (span <= 0) return `pheromone ${range.lo.toFixed(digits)} (even)`;
    return `pheromone ${range.lo.toFixed(digits)} (faint) to ${range.hi.toFixed(digits)} (strong)`;
}

function heatCanvas(ph) {
    const key = ph;
    if (heatCache.key === key) return heatCache.canvas;
    const c = document.createElement('canvas');
    c.width = ph.width;
    c.height = ph.height;
    const ctx = c.getContext('2d');
    const img = ctx.createImageData(ph.width, ph.height);
    const range = heatRange(ph);
    for (let i = 0; i < ph.width * ph.height; i++) {
        const v = ph.values[i];
        img.data.set(HEAT_RGB, 4 * i);
        if (!range || !(v > 0)) {
            img.data[4 * i + 3] = 0;
            continue;
        }
        // The range's low end faint but visible, its high end strong; an even field mid-way.
        const span = range.hi - range.lo;
        const t = span > 0 ? Math.max(0, Math.min(1, (v - range.lo) / span)) : 0.5;
        img.data[4 * i + 3] = Math.round(20 + Math.sqrt(t) * 160);
    }
    ctx.putImageData(img, 0, 0);
    heatCache = {key, canvas: c};
    return c;
}

// The block side of a downsampled field: the smallest b with ceil(w / b) x ceil(h / b) = its
// size.
function heatBlock(ph, w, h) {
    const fits = (b) => Math.ceil(w / b) === ph.width && Math.ceil(h / b) === ph.height;
    const guess = Math.max(1, Math.ceil(Math.max(w, h) / Math.max(ph.width, ph.height)));
    for (let b = Math.max(1, guess - 2); b <= guess + 2; b++)
        if (fits(b)) return b;
    return Math.max(w / ph.width, h / ph.height);  // not a block field: stretch it over the map
}

// The pheromone field ph over the map; the caller draws the obstacles over it.
export function drawPheromone(ctx, ph) {
    // One pheromone value per square block of cells, the last blocks past the map's edge.
    const {scale, ox, oy} = S.view;
    const b = heatBlock(ph, S.map.width, S.map.height);
    ctx.save();
    ctx.beginPath();
    ctx.rect(ox, oy, S.map.width * scale, S.map.height * scale);
    ctx.clip();
    ctx.drawImage(heatCanvas(ph), ox, oy, ph.width * b * scale, ph.height * b * scale);
    ctx.restore();
}

// Every run's paths; the player's run as its frame's best path (and the smoothed path at the
// last frame).
export function drawRuns(ctx, frame) {
    const width = Math.max(2, Math.min(10, S.view.scale * 0.3));
    for (const run of S.runs) {
        const res = run.result;
        if (run === S.player.run && frame) {
            polyline(ctx, frame.best_path, run.color, width);
            if (S.player.frame === res.iterations.length - 1) {
                polyline(ctx, res.waypoints, run.color, width * 0.6, [width * 1.5, width]);
            }
            continue;
        }
        polyline(ctx, res.path, run.color, width);
        if (res.smoothing !== 'none')
            polyline(ctx, res.waypoints, run.color, width * 0.6, [width * 1.5, width]);
    }
}

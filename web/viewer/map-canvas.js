// The map canvas: the cells as one pixel per cell scaled to the view, the overlays of overlay.js,
// cell borders when zoomed in, start and goal; fitting and zooming the view.
import {drawPheromone, drawRuns, heatLegend, resetHeat} from './overlay.js';
import {$, BACKGROUND, CELL_RGB, currentFrame, S} from './state.js';
import {canvasSize, cellToCanvas} from './view.js';

let mapImage = null;       // one pixel per cell
let obstacleImage = null;  // obstacles only, drawn over the heat overlay

// The pictures of S.map, drawn scaled on every redraw.
export function buildMapImages() {
    const {width: w, height: h, cells} = S.map;
    mapImage = document.createElement('canvas');
    obstacleImage = document.createElement('canvas');
    mapImage.width = obstacleImage.width = w;
    mapImage.height = obstacleImage.height = h;
    const a = mapImage.getContext('2d').createImageData(w, h);
    const b = obstacleImage.getContext('2d').createImageData(w, h);
    for (let i = 0; i < w * h; i++) {
        const ch = cells[i];
        const rgb = CELL_RGB[ch] || CELL_RGB['1'];
        a.data.set(rgb, 4 * i);
        a.data[4 * i + 3] = 255;
        if (ch !== '0') {
            b.data.set(rgb, 4 * i);
            b.data[4 * i + 3] = 255;
        }
    }
    mapImage.getContext('2d').putImageData(a, 0, 0);
    obstacleImage.getContext('2d').putImageData(b, 0, 0);
    resetHeat();
}

export function fitView() {
    if (!S.map) return;
    const [cw, ch] = canvasSize();
    const scale = Math.max(1e-3, Math.min(cw / S.map.width, ch / S.map.height) * 0.96);
    S.view = {scale, ox: (cw - S.map.width * scale) / 2, oy: (ch - S.map.height * scale) / 2};
    draw();
}
export function zoomAt(px, py, factor) {
    const v = S.view;
    const scale = Math.min(400, Math.max(0.01, v.scale * factor));
    const f = scale / v.scale;
    S.view = {scale, ox: px - (px - v.ox) * f, oy: py - (py - v.oy) * f};
    draw();
}

function resizeCanvas() {
    const c = $('map-canvas');
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(1, Math.round(c.clientWidth * dpr));
    const h = Math.max(1, Math.round(c.clientHeight * dpr));
    if (c.width !== w || c.height !== h) {
        c.width = w;
        c.height = h;
    }
}

export function draw() {
    const c = $('map-canvas');
    resizeCanvas();
    const ctx = c.getContext('2d');
    const dpr = window.devicePixelRatio || 1;
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    const [cw, ch] = canvasSize();
    ctx.fillStyle = BACKGROUND;
    ctx.fillRect(0, 0, cw, ch);
    if (!S.map || !mapImage) return;
    const {scale, ox, oy} = S.view;
    const W = S.map.width * scale;
    const H = S.map.height * scale;
    ctx.imageSmoothingEnabled = false;
    ctx.drawImage(mapImage, ox, oy, W, H);

    const frame = currentFrame();
    // The legend states the overlay's range: the frame's smallest to largest pheromone.
    const heatShown = !!(frame && frame.pheromone && $('show-heat').checked);
    $('heat-range').textContent = heatLegend(heatShown ? frame.pheromone : null);
    if (heatShown) {
        drawPheromone(ctx, frame.pheromone);
        ctx.drawImage(obstacleImage, ox, oy, W, H);
    }
    if (scale >= 10) {
        // Cell borders: thin, so a cell centre keeps its colour.
        ctx.strokeStyle = 'rgba(0,0,0,0.08)';
        ctx.lineWidth = 1;
        ctx.beginPath();
        for (let x = 0; x <= S.map.width; x++) {
            ctx.moveTo(ox + x * scale, oy);
            ctx.lineTo(ox + x * scale, oy + H);
        }
        for (let y = 0; y <= S.map.height; y++) {
            ctx.moveTo(ox, oy + y * scale);
            ctx.lineTo(ox + W, oy + y * scale);
        }
        ctx.stroke();
    }

    drawRuns(ctx, frame);

    const r = Math.max(4, Math.min(12, scale * 0.4));
    const marker = (cell, fill, ring) => {
        if (!cell) return;
        const [px, py] = cellToCanvas(cell[0], cell[1]);
        ctx.beginPath();
        ctx.arc(px, py, r, 0, 2 * Math.PI);
        ctx.fillStyle = fill;
        ctx.fill();
        ctx.lineWidth = Math.max(2, r * 0.35);
        ctx.strokeStyle = ring;
        ctx.stroke();
    };
    marker(S.start, '#ffffff', '#000000');
    marker(S.goal, '#000000', '#ffffff');
}

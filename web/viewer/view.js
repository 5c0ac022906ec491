// The view transform: cell <-> canvas (CSS pixels from the canvas' top-left corner).
import {$, S} from './state.js';

export function cellToCanvas(x, y) {
    const v = S.view;
    return [v.ox + (x + 0.5) * v.scale, v.oy + (y + 0.5) * v.scale];
}
export function canvasToCell(px, py) {
    const v = S.view;
    return [Math.floor((px - v.ox) / v.scale), Math.floor((py - v.oy) / v.scale)];
}
export function canvasSize() {
    const c = $('map-canvas');
    return [c.clientWidth, c.clientHeight];
}

// The convergence chart of the colony player: an SVG of the shortest length so far per traced
// iteration (the run's colour; it never rises), each iteration's best (grey) and the shown frame
// (dashed). A planner's own "best" is by its fitness (saco-paper's weighs turning too), so the
// frames' best_length can rise; the curve is the running minimum of the lengths instead, as the
// bench's convergence series is.
import {fmt} from './format.js';
import {$} from './state.js';

export function drawConvergence(run, frameIndex) {
    const svg = $('convergence');
    const W = 320, H = 150, L = 46, R = 8, T = 10, B = 26;
    const its = run.result.iterations;
    const trace = Array.isArray(run.result.trace) ? run.result.trace : [];
    const ys = its.map((f) => f.best_length)
                   .concat(trace.map((t) => t.best_length))
                   .filter((v) => typeof v === 'number');
    const x0 = Math.min(its[0].iteration, trace.length ? trace[0].iteration : Infinity);
    const x1 = Math.max(its[its.length - 1].iteration, x0 + 1);
    let y0 = ys.length ? Math.min(...ys) : 0;
    let y1 = ys.length ? Math.max(...ys) : 1;
    if (y1 - y0 < 1e-9) {
        y0 -= 1;
        y1 += 1;
    }
    const sx = (x) => L + ((x - x0) / (x1 - x0)) * (W - L - R);
    const sy = (y) => T + (1 - (y - y0) / (y1 - y0)) * (H - T - B);
    const line = (pts) => pts.filter((p) => typeof p[1] === 'number')
                              .map((p) => `${sx(p[0]).toFixed(1)},${sy(p[1]).toFixed(1)}`)
                              .join(' ');
    // The shortest length seen by each frame: the frames' and every traced iteration's up to it.
    const shortest = [];
    let low = Infinity, t = 0;
    for (const f of its) {
        for (; t < trace.length && trace[t].iteration <= f.iteration; t++)
            if (typeof trace[t].best_length === 'number') low = Math.min(low, trace[t].best_length);
        if (typeof f.best_length === 'number') low = Math.min(low, f.best_length);
        shortest.push([f.iteration, Number.isFinite(low) ? low : null]);
    }
    const cur = its[frameIndex];
    const curShortest = shortest[frameIndex][1];
    const parts = [
        `<line x1="${L}" y1="${H - B}" x2="${W - R}" y2="${H - B}" stroke="#889"/>`,
        `<line x1="${L}" y1="${T}" x2="${L}" y2="${H - B}" stroke="#889"/>`,
        `<text x="${L - 4}" y="${T + 8}" font-size="10" text-anchor="end">${fmt(y1, 2)}</text>`,
        `<text x="${L - 4}" y="${H - B}" font-size="10" text-anchor="end">${fmt(y0, 2)}</text>`,
        `<text x="${L}" y="${H - B + 12}" font-size="10">${x0}</text>`,
        `<text x="${W - R}" y="${H - B + 12}" font-size="10" text-anchor="end">${x1}</text>`,
        `<text x="${(L + W - R) / 2}" y="${
            H - 2}" font-size="10" text-anchor="middle">iteration</text>`,
        `<polyline class="iteration-best" fill="none" stroke="#b8c0cc" stroke-width="1" points="${
            line(trace.map((t) => [t.iteration, t.best_length]))}"/>`,
        `<polyline class="best-so-far" fill="none" stroke="${run.color}" stroke-width="2" points="${
            line(shortest)}"/>`,
        `<line class="current" data-iteration="${cur.iteration}" x1="${sx(cur.iteration)}" y1="${
            T}" x2="${sx(cur.iteration)}" y2="${H - B}" stroke="#000" stroke-dasharray="3,2"/>`,
    ];
    if (typeof curShortest === 'number') {
        parts.push(`<circle cx="${sx(cur.iteration)}" cy="${sy(curShortest)}" r="3" fill="${
            run.color}"/>`);
    }
    parts.push(`<title>shortest length so far (colour, never rising) and each iteration's ${
        'best (grey)'}</title>`);
    svg.innerHTML = parts.join('');
}

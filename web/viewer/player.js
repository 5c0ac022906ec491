// The colony player: one traced iteration of a colony run at a time (play/pause, step, slider),
// drawn on the map and marked on the convergence chart.
import {drawConvergence} from './chart.js';
import {fmt} from './format.js';
import {draw} from './map-canvas.js';
import {$, S} from './state.js';

export function setPlayer(run) {
    stopPlaying();
    S.player.run = run;
    S.player.frame = run ? run.result.iterations.length - 1 : 0;
    renderPlayer();
}

export function stopPlaying() {
    if (S.player.timer) clearInterval(S.player.timer);
    S.player.timer = null;
    $('player-play').innerHTML = '&#9654;';
}

export function stepPlayer(delta) {
    const r = S.player.run;
    if (!r) return;
    const n = r.result.iterations.length;
    S.player.frame = Math.max(0, Math.min(n - 1, S.player.frame + delta));
    renderPlayer();
    draw();
}

export function togglePlay() {
    const r = S.player.run;
    if (!r) return;
    if (S.player.timer) {
        stopPlaying();
        return;
    }
    if (S.player.frame >= r.result.iterations.length - 1) S.player.frame = 0;
    $('player-play').innerHTML = '&#10074;&#10074;';
    S.player.timer = setInterval(() => {
        if (S.player.frame >= r.result.iterations.length - 1)
            stopPlaying();
        else
            stepPlayer(1);
    }, 120);
    renderPlayer();
    draw();
}

export function renderPlayer() {
    const r = S.player.run;
    $('player').hidden = !r;
    if (!r) return;
    const its = r.result.iterations;
    const f = its[S.player.frame];
    const slider = $('player-slider');
    slider.max = String(its.length - 1);
    slider.value = String(S.player.frame);
    const label = $('iter-label');
    label.dataset.iteration = String(f.iteration);
    label.dataset.frame = String(S.player.frame);
    label.textContent = `${r.planner}: iteration ${f.iteration} / ${
        its[its.length - 1].iteration}, best ${fmt(f.best_length, 2)}`;
    drawConvergence(r, S.player.frame);
}

// The page's inputs wired to S: the canvas (pan, zoom, clicks that set start and goal, the cell
// under the pointer), the map and planner forms, the run buttons and the player's controls.
import {loadMap, plan} from './actions.js';
import {draw, fitView, zoomAt} from './map-canvas.js';
import {buildParams} from './params.js';
import {renderPlayer, setPlayer, stepPlayer, stopPlaying, togglePlay} from './player.js';
import {renderRuns} from './runs.js';
import {$, COST_INPUTS, S} from './state.js';
import {renderEndpoints} from './status.js';
import {updateUrl} from './url.js';
import {canvasSize, canvasToCell} from './view.js';

export function setupCanvas() {
    const c = $('map-canvas');
    let drag = null;
    const local = (e) => {
        const r = c.getBoundingClientRect();
        return [e.clientX - r.left, e.clientY - r.top];
    };
    c.addEventListener('pointerdown', (e) => {
        if (e.button !== 0) return;
        drag = {x: e.clientX, y: e.clientY, ox: S.view.ox, oy: S.view.oy, moved: false};
        c.setPointerCapture(e.pointerId);
    });
    c.addEventListener('pointermove', (e) => {
        const [px, py] = local(e);
        if (S.map) {
            const [x, y] = canvasToCell(px, py);
            const inside = x >= 0 && y >= 0 && x < S.map.width && y < S.map.height;
            const kinds = {'0': 'free', '1': 'obstacle', '2': 'inflation margin', '3': 'unknown'};
            $('hover-cell').textContent =
                inside ? `(${x}, ${y}) ${kinds[S.map.cells[y * S.map.width + x]] || ''}` : '';
        }
        if (!drag) return;
        const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
        if (Math.abs(dx) + Math.abs(dy) > 3) drag.moved = true;
        if (drag.moved) {
            S.view.ox = drag.ox + dx;
            S.view.oy = drag.oy + dy;
            draw();
        }
    });
    c.addEventListener('pointerup', (e) => {
        if (!drag) return;
        const moved = drag.moved;
        drag = null;
        if (moved || !S.map) return;
        const [px, py] = local(e);
        const [x, y] = canvasToCell(px, py);
        if (x < 0 || y < 0 || x >= S.map.width || y >= S.map.height) return;
        if (e.shiftKey || S.clickMode === 'goal')
            S.goal = [x, y];
        else
            S.start = [x, y];
        renderEndpoints();
        draw();
        updateUrl();
    });
    c.addEventListener('pointercancel', () => (drag = null));
    c.addEventListener('wheel', (e) => {
        e.preventDefault();
        const [px, py] = local(e);
        zoomAt(px, py, Math.exp(-e.deltaY * 0.0015));
    }, {passive: false});
    const centre = () => canvasSize().map((v) => v / 2);
    $('zoom-in').addEventListener('click', () => zoomAt(...centre(), 1.25));
    $('zoom-out').addEventListener('click', () => zoomAt(...centre(), 0.8));
    $('zoom-fit').addEventListener('click', fitView);
    let fitted = false;
    new ResizeObserver(() => {
        if (!fitted && S.map) {
            fitted = true;
            fitView();
        } else {
            draw();
        }
    }).observe(c);
}

export function setupControls() {
    $('map-select').addEventListener('change', (e) => loadMap(e.target.value, false));
    $('inflate').addEventListener('change', (e) => {
        S.inflate = e.target.value.trim();
        if (S.mapName) loadMap(S.mapName, true);
    });
    $('inflation-rule').addEventListener('change', (e) => {
        S.inflationRule = e.target.value;
        if (S.mapName) loadMap(S.mapName, true);
    });
    for (const [id, key] of COST_INPUTS) {
        $(id).addEventListener('change', (e) => {
            S.costs[key] = e.target.value.trim();
            updateUrl();
        });
    }
    $('planner-select').addEventListener('change', (e) => {
        S.plannerName = e.target.value;
        S.params = {};
        buildParams();
        updateUrl();
    });
    $('params-reset').addEventListener('click', (e) => {
        e.preventDefault();
        S.params = {};
        buildParams();
        updateUrl();
    });
    $('seed').addEventListener('change', (e) => {
        S.seed = e.target.value.trim();
        updateUrl();
    });
    $('smooth').addEventListener('change', (e) => {
        S.smooth = e.target.value;
        updateUrl();
    });
    for (const id of ['mode-start', 'mode-goal']) {
        $(id).addEventListener('change', (e) => (S.clickMode = e.target.value));
    }
    $('run').addEventListener('click', () => plan(false));
    $('add').addEventListener('click', () => plan(true));
    $('clear').addEventListener('click', () => {
        S.runs = [];
        setPlayer(null);
        renderRuns();
        draw();
        updateUrl();
    });
    $('player-back').addEventListener('click', () => {
        stopPlaying();
        stepPlayer(-1);
    });
    $('player-step').addEventListener('click', () => {
        stopPlaying();
        stepPlayer(1);
    });
    $('player-play').addEventListener('click', togglePlay);
    $('player-slider').addEventListener('input', (e) => {
        stopPlaying();
        S.player.frame = Number(e.target.value);
        renderPlayer();
        draw();
    });
    $('show-heat').addEventListener('change', draw);
}

// Options of a select, one per name.
export function fillSelect(sel, names) {
    sel.textContent = '';
    for (const n of names) {
        const o = document.createElement('option');
        o.value = o.textContent = n;
        sel.appendChild(o);
    }
}

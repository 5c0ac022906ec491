// The page's small outputs: the error line, the busy mark and the endpoint labels.
import {$, S} from './state.js';

export function showError(msg, status) {
    const e = $('error');
    e.textContent = msg ? 'error: ' + msg : '';
    e.dataset.status = status ? String(status) : '';
    e.hidden = !msg;
}

export function setBusy(delta) {
    S.busy += delta;
    $('busy').hidden = S.busy === 0;
    for (const id of ['run', 'add']) $(id).disabled = S.busy > 0;
}

export function renderEndpoints() {
    $('start-label').textContent = S.start ? `(${S.start.join(', ')})` : '-';
    $('goal-label').textContent = S.goal ? `(${S.goal.join(', ')})` : '-';
}

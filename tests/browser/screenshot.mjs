// Writes docs/images/viewer.png: the viewer against `$SACO serve` on a bundled map, with saco
// and astar overlaid and the colony player beside them.
//   SACO=build/release/saco node tests/browser/screenshot.mjs [OUT.png]
import {dirname, join} from 'node:path';
import {fileURLToPath} from 'node:url';

import {launch, openViewer, startServer, waitIdle} from './lib.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
const out = process.argv[2] || join(root, 'docs', 'images', 'viewer.png');
const server = await startServer();
const browser = await launch();
try {
    const page = await openViewer(
        browser, server, '/?map=movingai/random-32-32-10.map&planner=saco&seed=1&compare=astar');
    await waitIdle(page, 2);
    // A middle frame of the colony player, so the pheromone field shows.
    const n = await page.evaluate(() => window.sacoViewer.state().runs[1].result.iterations.length);
    await page.locator('#player-slider').fill(String(Math.floor(n / 3)));
    await page.screenshot({path: out, fullPage: true});
    console.log(`wrote ${out}`);
} finally {
    await browser.close();
    await server.stop();
}

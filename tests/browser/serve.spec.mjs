// `warpreel serve` driven in headless Chromium, as a user would: open the page, pick the GGX
// stage, drag the roughness slider, type a bad value, and keep a screenshot.
//
//   node tests/browser/serve.spec.mjs path/to/warpreel     (run by ctest as serve_browser)
//
// Exits 77 (ctest's SKIP_RETURN_CODE) when Chromium or playwright-core is missing:
//   apt-get install -y chromium && npm ci --prefix tests/browser
import { spawn } from 'node:child_process';
import { existsSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';

const kSkip = 77;
const kChromium = '/usr/bin/chromium';
const binary = process.argv[2];
const screenshot = path.resolve(process.argv[3] || 'serve-screenshot.png');

if (!binary || !existsSync(binary)) {
  console.error('usage: node serve.spec.mjs path/to/warpreel [screenshot.png]');
  process.exit(2);
}
if (!existsSync(kChromium)) {
  console.log(`SKIP: ${kChromium} is not installed (apt-get install -y chromium)`);
  process.exit(kSkip);
}
let chromium;
try {
  ({ chromium } = await import('playwright-core'));
} catch {
  console.log('SKIP: playwright-core is not installed (npm ci --prefix tests/browser)');
  process.exit(kSkip);
}

function check(condition, what) {
  if (!condition) throw new Error(`FAILED: ${what}`);
  console.log(`ok: ${what}`);
}

/// Starts `warpreel serve SCENE --port 0` and resolves with its URL from the line it prints.
function serve(scene) {
  const child = spawn(binary, ['serve', scene, '--port', '0'], { stdio: ['ignore', 'inherit', 'pipe'] });
  return new Promise((resolve, reject) => {
    let err = '';
    const timer = setTimeout(() => reject(new Error(`warpreel serve printed no address: ${err}`)), 15000);
    child.stderr.on('data', (chunk) => {
      err += chunk;
      process.stderr.write(chunk);
      const m = /^serving \S+ at (http:\/\/127\.0\.0\.1:\d+\/)$/m.exec(err);
      if (m) {
        clearTimeout(timer);
        resolve({ child, url: m[1] });
      }
    });
    child.on('exit', (code) => reject(new Error(`warpreel serve exited with ${code}: ${err}`)));
  });
}

const profile = mkdtempSync(path.join(tmpdir(), 'warpreel-chromium-'));
let server = null;
let context = null;
try {
  server = await serve('ggx');
  context = await chromium.launchPersistentContext(profile, {
    executablePath: kChromium,
    headless: true,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--no-first-run'],
    viewport: { width: 1500, height: 1100 },
  });
  const page = context.pages()[0] || (await context.newPage());
  const consoleErrors = [];
  page.on('pageerror', (e) => consoleErrors.push(e.message));
  // Everything the page loads comes from the server: nothing from the internet
  const foreign = [];
  page.on('request', (r) => {
    if (!r.url().startsWith(server.url) && !r.url().startsWith('blob:') && !r.url().startsWith('data:')) foreign.push(r.url());
  });

  await page.goto(server.url);
  await page.waitForSelector('body[data-ready="true"]', { timeout: 15000 });
  await page.waitForFunction(() => Number(document.getElementById('picture').dataset.version) >= 1);
  check(await page.locator('#stages button').count() === 4, 'a button per stage of both panels');

  // Lanes idle and the picture showing the latest settings
  const settled = () => page.waitForFunction(() => {
    const c = document.body.classList;
    return !c.contains('busy-picture') && !c.contains('busy-command') &&
      document.getElementById('picture').dataset.url !== undefined;
  }, null, { timeout: 20000 });

  await page.click('#stage-1-2');
  await page.waitForSelector('#param-alpha_x');
  await page.waitForFunction(() => (document.getElementById('picture').dataset.url || '').includes('stage=2'));
  await settled();
  const before = await page.locator('#picture').screenshot();
  const commandBefore = await page.locator('#command-render').textContent();
  check(commandBefore.startsWith('warpreel render ggx'), `the reproduce command names the scene: ${commandBefore}`);

  // Drag the roughness slider from near its left end to near its right end, as a hand would
  const box = await page.locator('#param-alpha_x').boundingBox();
  const y = box.y + box.height / 2;
  await page.mouse.move(box.x + box.width * 0.1, y);
  await page.mouse.down();
  for (let i = 1; i <= 20; ++i) await page.mouse.move(box.x + box.width * (0.1 + 0.04 * i), y);
  await page.mouse.up();
  const alpha = await page.locator('#param-alpha_x-value').inputValue();
  check(Number(alpha) > 0.5, `the slider moved alpha_x to ${alpha}`);
  await page.waitForFunction((a) => (document.getElementById('picture').dataset.url || '').includes(`alpha_x%3D${a}`), alpha,
    { timeout: 20000 });
  await page.waitForFunction((a) => document.getElementById('command-render').textContent.includes(`alpha_x=${a}`), alpha);
  await settled();
  const after = await page.locator('#picture').screenshot();
  check(!before.equals(after), 'the picture changed with the roughness');
  const commandAfter = await page.locator('#command-render').textContent();
  check(commandAfter !== commandBefore && commandAfter.includes(`--set panel.1.stage.2.alpha_x=${alpha}`),
    `the reproduce command changed with it: ${commandAfter}`);
  const still = await page.locator('#command-still').textContent();
  check(still.includes('warpreel stage ggx') && still.includes('--stage 2'), `the still's command: ${still}`);
  check((await page.locator('#p-value').textContent()).startsWith('p = '), 'the chi-square p-value is shown');

  // A bad value: the loader's message on the page, and the page recovers
  await page.fill('#param-alpha_x-value', '-1');
  await page.press('#param-alpha_x-value', 'Enter');
  await page.waitForSelector('#error:not([hidden])', { timeout: 10000 });
  const error = await page.locator('#error').textContent();
  check(/alpha_x/.test(error) && /-1/.test(error), `the error is shown: ${error}`);
  await page.fill('#param-alpha_x-value', '0.25');
  await page.press('#param-alpha_x-value', 'Enter');
  await page.waitForSelector('#error', { state: 'hidden', timeout: 10000 });
  check(true, 'the error goes once the value is valid again');

  // Toggles: grid lines change the picture; the histogram view appears
  await settled();
  const plain = await page.locator('#picture').screenshot();
  await page.check('#grid-lines');
  await page.waitForFunction(() => (document.getElementById('picture').dataset.url || '').includes('grid_lines'));
  await settled();
  check(!plain.equals(await page.locator('#picture').screenshot()), 'grid lines change the picture');
  await page.check('#show-histogram');
  await page.waitForFunction(() => document.getElementById('histogram').src.startsWith('blob:'), null, { timeout: 30000 });
  check(true, 'the histogram-versus-pdf view is drawn');

  // Scrubbing time leaves the still for a frame of the animation
  await page.locator('#time').fill('45');
  await page.waitForFunction(() => (document.getElementById('picture').dataset.url || '').includes('frame=45'));
  check((await page.locator('#command-still').textContent()).includes('--frames 45:46'), 'the frame command follows the slider');

  // Latency at 10k points as the page measures it: from the request to the decoded picture
  await page.uncheck('#show-histogram');
  await page.click('#stage-1-2');
  await page.fill('#count', '10000');
  await page.press('#count', 'Enter');
  await page.waitForFunction(() => (document.getElementById('picture').dataset.url || '').includes('count%3D10000'));
  const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
  for (const format of ['svg', 'png']) {
    await page.selectOption('#format', format);
    const times = [];
    for (let i = 0; i < 9; ++i) {
      const a = (0.1 + 0.05 * i).toFixed(2);
      await settled();
      await page.fill('#param-alpha_x-value', a);
      await page.press('#param-alpha_x-value', 'Enter');
      await page.waitForFunction(([f, a]) => {
        const u = document.getElementById('picture').dataset.url || '';
        return u.includes(`frame.${f}?`) && u.includes(`alpha_x%3D${a}&`);
      }, [format, a]);
      times.push(Number(await page.locator('#picture').getAttribute('data-ms')));
    }
    console.log(`10k points, ${format}: median ${median(times)} ms, all ${times.join(' ')}`);
    // Loose: the goal is ~100 ms; a loaded CI machine must not fail the test for being slow
    check(median(times) < 2000, `10k-point ${format} pictures arrive in ${median(times)} ms (median)`);
  }
  await page.selectOption('#format', 'png');
  await page.check('#show-histogram');
  await settled();

  await page.waitForFunction(() => !document.body.classList.contains('busy-stats') &&
    !document.body.classList.contains('busy-histogram'), null, { timeout: 30000 });
  await page.screenshot({ path: screenshot, fullPage: true });
  console.log(`screenshot: ${screenshot}`);
  check(foreign.length === 0, `nothing fetched from elsewhere ${foreign.join(' ')}`);

  // Edit, save, see: a scene file edited on disk is followed by the page within about a second,
  // and a broken edit shows its error while the last good picture stays
  server.child.kill('SIGTERM');
  const folder = mkdtempSync(path.join(tmpdir(), 'warpreel-watch-'));
  const file = path.join(folder, 'mine.toml');
  const scene = (scale) => `[[warp]]\nname = "mine"\ndomain = "disk"\nparams = { k = { value = ${scale}, min = 0, max = 1 } }\n` +
    `sample = ["k*sqrt(u1)*cos(2*pi*u2)", "k*sqrt(u1)*sin(2*pi*u2)"]\n[[stage]]\nwarp = "mine"\n`;
  writeFileSync(file, scene(0.5));
  server = await serve(file);
  await page.goto(server.url);
  await page.waitForSelector('body[data-ready="true"]', { timeout: 15000 });
  await page.waitForFunction(() => Number(document.getElementById('picture').dataset.version) >= 1);
  const shown = await page.locator('#picture').getAttribute('data-version');
  const t0 = Date.now();
  writeFileSync(file, scene(0.9));
  await page.waitForFunction((v) => document.body.dataset.reloads === '1' &&
    Number(document.getElementById('picture').dataset.version) > Number(v), shown, { timeout: 10000 });
  console.log(`an edit on disk reached the page in ${Date.now() - t0} ms`);
  check(Date.now() - t0 < 5000, 'the page follows an edit of the scene file');
  const good = await page.locator('#picture').getAttribute('src');
  writeFileSync(file, scene(0.9).replace('sqrt(u1)*cos', 'sqrt(u1)*coss'));
  await page.waitForFunction(() => !document.getElementById('error').hidden, null, { timeout: 10000 });
  const message = await page.locator('#error').textContent();
  check(/mine\.toml:\d+:\d+: .*unknown function "coss"/.test(message), `a broken edit shows its line and column: ${message}`);
  check((await page.locator('#picture').getAttribute('src')) === good, 'the last good picture stays');
  writeFileSync(file, scene(0.7));
  await page.waitForFunction(() => document.body.dataset.reloads === '2' && document.getElementById('error').hidden,
    null, { timeout: 10000 });
  check(true, 'a mended file clears the error');
  rmSync(folder, { recursive: true, force: true });
  check(consoleErrors.length === 0, `no script errors ${consoleErrors.join('; ')}`);
  console.log('PASS');
} catch (e) {
  console.error(e.message);
  process.exitCode = 1;
} finally {
  if (context) await context.close();
  if (server) server.child.kill('SIGTERM');
  rmSync(profile, { recursive: true, force: true });
}

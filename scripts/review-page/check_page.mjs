// SPDX-License-Identifier: GPL-3.0-or-later
// Opens a hullmap review page from disk in headless Chromium (Debian's,
// driven by puppeteer-core) and checks what a reviewer would see and do:
// the model loads with no console error, the viewer is not blank, a click
// on the hull picks a region; with --rate it rates a region and downloads
// ratings.json, with --expect it checks a rating shown. Prints one JSON
// object; exits 1 where a check fails.
//
//   node check_page.mjs --page OUT/index.html --screenshot shot.png
//       [--rate REGION:LOF:IMO:NOTE --downloads DIR] [--expect REGION:LOF:IMO:NOTE]
import fs from 'node:fs';
import path from 'node:path';
import puppeteer from 'puppeteer-core';

const args = {};
for (let i = 2; i < process.argv.length; i += 2) args[process.argv[i].replace(/^--/, '')] = process.argv[i + 1];
const parseRating = (text) => {
  const [region, lof, imo, ...note] = text.split(':');
  return {region, lof, imo, note: note.join(':')};
};

const failures = [];
const result = {page: args.page, console_errors: []};
const browser = await puppeteer.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  headless: true,
  // WebGL on the CPU (SwiftShader): the machines have no GPU.
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--window-size=1400,1000'],
});
try {
  const page = await browser.newPage();
  await page.setViewport({width: 1400, height: 900});
  page.on('console', (message) => { if (message.type() === 'error') result.console_errors.push(message.text()); });
  page.on('pageerror', (error) => result.console_errors.push(String(error)));
  page.on('requestfailed', (request) => result.console_errors.push('failed to load ' + request.url()));
  await page.goto('file://' + path.resolve(args.page));
  await page.waitForFunction(() => window.hullmapReviewReady, {timeout: 60000});
  result.seconds_to_model = await page.evaluate(() => window.hullmapReviewReady.seconds);
  await new Promise((resolve) => setTimeout(resolve, 300));  // a frame or two after the first render
  // The share of the viewer's pixels that are not its background.
  result.model_pixel_fraction = await page.evaluate(() => {
    const canvas = document.querySelector('#viewer canvas');
    const copy = document.createElement('canvas');
    copy.width = canvas.width;
    copy.height = canvas.height;
    const context = copy.getContext('2d');
    context.drawImage(canvas, 0, 0);
    const pixels = context.getImageData(0, 0, copy.width, copy.height).data;
    let model = 0;
    for (let i = 0; i < pixels.length; i += 4) {
      if (Math.abs(pixels[i] - 0x20) + Math.abs(pixels[i + 1] - 0x30) + Math.abs(pixels[i + 2] - 0x40) > 24) ++model;
    }
    return model / (pixels.length / 4);
  });
  if (result.model_pixel_fraction < 0.05) failures.push('the viewer is nearly blank');
  if (args.screenshot) await page.screenshot({path: args.screenshot});  // what a reviewer sees first
  // A click at the viewer's centre, where the framed hull is.
  const viewer = await (await page.$('#viewer canvas')).boundingBox();
  await page.mouse.click(viewer.x + viewer.width / 2, viewer.y + viewer.height / 2);
  result.clicked_region = await page.evaluate(() => window.hullmapSelectedRegion ?? null);
  if (result.clicked_region === null) failures.push('a click on the hull picked no region');
  const known = await page.evaluate((region) => window.hullmapReview.coverage.regions.some((r) => r.region === region),
                                    result.clicked_region);
  if (result.clicked_region !== null && !known) failures.push('the region clicked is not one of the report\'s');
  result.tinted_triangles = await page.evaluate(() => window.hullmapTintedTriangles ?? 0);
  if (result.tinted_triangles === 0) failures.push('the region clicked is not tinted on the model');
  if (args.screenshot) await page.screenshot({path: args.screenshot.replace(/\.png$/, '_picked.png')});
  if (args.rate) {
    const rating = parseRating(args.rate);
    const row = `#regions tr[data-region="${rating.region}"]`;
    if (!(await page.$(row))) failures.push('no row for region ' + rating.region);
    await page.select(`${row} select.level_of_fouling`, rating.lof);
    await page.select(`${row} select.imo_rating`, rating.imo);
    await page.type(`${row} input.note`, rating.note);
    const session = await page.createCDPSession();
    fs.mkdirSync(args.downloads, {recursive: true});
    await session.send('Browser.setDownloadBehavior', {behavior: 'allow', downloadPath: path.resolve(args.downloads)});
    await page.click('#download');
    const file = path.join(args.downloads, 'ratings.json');
    for (let wait = 0; wait < 100 && !fs.existsSync(file); ++wait) await new Promise((resolve) => setTimeout(resolve, 100));
    result.downloaded = fs.existsSync(file) ? file : null;
    if (!result.downloaded) failures.push('ratings.json was not downloaded');
  }
  if (args.expect) {
    const rating = parseRating(args.expect);
    const row = `#regions tr[data-region="${rating.region}"]`;
    result.shown = await page.evaluate((selector) => {
      const cells = document.querySelector(selector);
      return cells && {lof: cells.querySelector('select.level_of_fouling').value,
                       imo: cells.querySelector('select.imo_rating').value,
                       note: cells.querySelector('input.note').value};
    }, row);
    if (!result.shown || result.shown.lof !== rating.lof || result.shown.imo !== rating.imo || result.shown.note !== rating.note) {
      failures.push('the page does not show the rating ' + args.expect);
    }
  }
} catch (error) {
  failures.push(String(error));
} finally {
  await browser.close();
}
if (result.console_errors.length) failures.push('console errors');
result.failures = failures;
console.log(JSON.stringify(result, null, 2));
process.exit(failures.length ? 1 : 0);

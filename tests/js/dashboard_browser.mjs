// The dashboard in a real browser: Debian's Chromium (/usr/bin/chromium), headless, driven by
// puppeteer-core (pinned in package.json; it never downloads a browser).
//   node dashboard_browser.mjs URL SCREENSHOT.png
// Opens the page, waits until the plots advance, clicks enable and start periodic, waits for the
// supervisor's answers on the page, changes a gain in the parameter panel while the circle runs
// (PARAM_OK, accepted) and tries an out-of-bounds value (PARAM_BAD, refused), saves a screenshot
// and prints what it saw as one JSON line.
//   PARAM_SERVICE, PARAM_NAME, PARAM_OK, PARAM_BAD: argv[4..7] (default supervisor k0 80 5000)
// It asserts nothing itself: test_dashboard.py judges the JSON and the run log.
import puppeteer from "puppeteer-core";

const [url, screenshot, paramService = "supervisor", paramName = "k0", paramOk = "80", paramBad = "5000"] = process.argv.slice(2);
const browser = await puppeteer.launch({
  executablePath: process.env.HDRIVE_CHROMIUM || "/usr/bin/chromium",
  headless: true,
  // As root Chromium refuses to start without --no-sandbox.
  args: [...(process.getuid() === 0 ? ["--no-sandbox"] : []), "--window-size=1400,1300", "--disable-gpu",
    "--disable-extensions", "--no-first-run", "--mute-audio"],
  // The test machine is shared and loaded: generous limits (they bound a hang, they time nothing).
  protocolTimeout: 240000,
  defaultViewport: { width: 1400, height: 1300 },
});
const out = { errors: [], step: "launch" };
try {
  const page = await browser.newPage();
  page.on("pageerror", (e) => out.errors.push(String(e)));
  page.on("console", (m) => { if (m.type() === "error") out.errors.push(m.text()); });
  out.step = "load";
  await page.goto(url, { waitUntil: "load", timeout: 120000 });
  await page.waitForFunction(() => document.getElementById("connection").textContent === "connected", { timeout: 90000 });
  const seen = () => page.evaluate(() => ({
    samples: window.hdriveDashboard.samples,
    t: (() => { const c = window.hdriveDashboard.cols; const ts = c ? c[window.hdriveDashboard.index.t] : []; return ts.length ? ts[ts.length - 1] : null; })(),
    shown: document.getElementById("shown").textContent,
    samplesText: document.getElementById("samples").textContent,
  }));
  out.step = "first samples";
  await page.waitForFunction(() => window.hdriveDashboard.samples > 0, { timeout: 90000 });
  out.first = await seen();
  out.step = "100 more samples";
  await page.waitForFunction((n) => window.hdriveDashboard.samples >= n + 100, { timeout: 90000 }, out.first.samples);
  out.later = await seen();
  out.plots = await page.evaluate(() => window.hdrivePlots.map((p) => ({ title: p.spec.title, series: p.spec.series, shown: p.shown })));
  out.step = "service table";
  await page.waitForFunction(() => document.querySelectorAll("#services tbody tr").length >= 5, { timeout: 90000 });
  out.services = await page.evaluate(() => [...document.querySelectorAll("#services tbody tr")].map((r) => [...r.cells].map((c) => c.textContent)));
  const click = async (command, argument) => {
    const sel = `#commands button[data-command="${command}"]` + (argument ? `[data-argument="${argument}"]` : "");
    out.step = "command " + command;
    await page.click(sel);
    const li = `#acks li[data-command="${command}"][data-argument="${argument || ""}"]`;
    await page.waitForSelector(li, { timeout: 90000 });
    return page.$eval(li, (e) => ({ accepted: e.dataset.accepted === "true", text: e.textContent }));
  };
  out.enable = await click("enable");
  out.start = await click("start", "periodic");
  out.step = "state running";
  await page.waitForFunction(() => document.getElementById("state").textContent === "running", { timeout: 90000 });
  // Three seconds of the circle in the 10 s window, then the picture.
  await page.waitForFunction((t0) => window.hdriveDashboard.cols[window.hdriveDashboard.index.t].at(-1) > t0 + 3,
    { timeout: 90000 }, out.later.t);
  out.running = await seen();
  // The parameter panel: the service's table from its list answer, then two sets through it.
  out.step = "parameter table";
  const row = `#param-tables div[data-service="${paramService}"] tr[data-name="${paramName}"]`;
  await page.waitForSelector(row, { timeout: 90000 });
  out.paramRow = await page.$eval(row, (r) => [...r.cells].slice(0, 6).map((c) => c.textContent));
  const setParam = async (value) => {
    out.step = "set " + paramName + " " + value;
    const before = await page.$$eval("#param-answers li", (l) => l.length);
    await page.$eval(row + " input", (e) => { e.value = ""; });
    await page.type(row + " input", value);
    await page.click(row + " button");
    await page.waitForFunction((n) => document.querySelectorAll("#param-answers li").length > n, { timeout: 90000 }, before);
    return page.$eval("#param-answers li", (e) => ({ accepted: e.dataset.accepted === "true", service: e.dataset.service,
      name: e.dataset.name, text: e.textContent }));
  };
  out.paramOk = await setParam(paramOk);
  out.paramOkCell = await page.$eval(row + " td.value", (e) => e.textContent);
  out.paramBad = await setParam(paramBad);
  out.paramBadCell = await page.$eval(row + " td.value", (e) => e.textContent);
  // The longest window: more samples than pixels, drawn as min/max pairs per pixel.
  out.step = "10 min window";
  await page.select("#window", "600");
  // Wait for more than two samples per pixel (a loaded machine may not have them yet).
  await page.waitForFunction(() => window.hdrivePlots.every((p) => p.shown > 0 && p.shown < window.hdriveDashboard.cols[0].length &&
                                                                 2 * p.plot.bbox.width / devicePixelRatio + 2 < window.hdriveDashboard.cols[0].length),
    { timeout: 90000 });
  out.long = await page.evaluate(() => ({ samples: window.hdriveDashboard.cols[0].length,
    plots: window.hdrivePlots.map((p) => ({ shown: p.shown, width: p.plot.bbox.width / devicePixelRatio })) }));
  await page.select("#window", "10");
  out.state = await page.$eval("#state", (e) => e.textContent);
} catch (e) {
  out.errors.push(out.step + ": " + String(e));
} finally {
  // The picture also when a step failed: it shows what the page showed then.
  const [page] = (await browser.pages()).slice(-1);
  if (page) await page.screenshot({ path: screenshot, fullPage: true }).catch((e) => out.errors.push("screenshot: " + e));
  await browser.close();
}
console.log(JSON.stringify(out));

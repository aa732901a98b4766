// Tests of the JS client against a real flatcutd at FLATCUT_URL (tests/clients/with_server.py starts
// one with --workers 1, so that a second job waits in the queue). Run: node --test
import assert from "node:assert/strict";
import { readFile, rm, writeFile } from "node:fs/promises";
import { test } from "node:test";

import { FlatcutClient, FlatcutError, JobFailed, newIdempotencyKey } from "./flatcut.js";

const url = process.env.FLATCUT_URL;
const skip = url ? false : "FLATCUT_URL is not set (run through tests/clients/with_server.py)";
const cow = await readFile(new URL("../../tests/data/cow.obj", import.meta.url));
const COW_FACES = 5804;

function curvedPatch(n = 6) {
  const vertices = [];
  const faces = [];
  for (let i = 0; i <= n; ++i) for (let j = 0; j <= n; ++j) vertices.push([i, j, 0.3 * Math.sin(i * 0.5) * Math.cos(j * 0.5)]);
  for (let i = 0; i < n; ++i) {
    for (let j = 0; j < n; ++j) {
      const a = i * (n + 1) + j;
      faces.push([a, a + n + 1, a + n + 2], [a, a + n + 2, a + 1]);
    }
  }
  return { vertices, faces };
}

test("a mesh file goes through and its results read back", { skip }, async () => {
  const client = new FlatcutClient(url);
  const job = await client.submitFile(cow, "obj", { strategy: "auto", units: "mm", paper: "a4" });
  assert.equal(job.state, "queued");
  const seen = [];
  const final = await client.wait(job.id, { signal: AbortSignal.timeout(120_000), onProgress: (s) => seen.push(s.state) });
  assert.equal(final.state, "succeeded");
  assert.equal(seen.at(-1), "succeeded");
  const result = await client.result(job.id);
  assert.equal(result.format, "flatcut.result/1");
  assert.ok(result.seams.paths.length > 0);
  assert.equal(result.pattern.faces.length, COW_FACES);
  assert.equal(result.metrics.flipped_triangles, 0);
  const svg = await client.result(job.id, "svg");
  assert.match(svg, /^<\?xml[\s\S]*<svg[\s\S]*<\/svg>\s*$/);
  const obj = await client.result(job.id, "obj");
  assert.equal(obj.split("\n").filter((line) => line.startsWith("f ")).length, COW_FACES);
  const pb = await client.result(job.id, "protobuf");
  assert.ok(pb instanceof Uint8Array && pb.length > 1000);
  const pdf = await client.result(job.id, "pdf");
  assert.ok(pdf instanceof Uint8Array && new TextDecoder().decode(pdf.slice(0, 5)) === "%PDF-");
});

const UUID_V4 = /^[0-9a-f]{8}-[0-9a-f]{4}-4[0-9a-f]{3}-[89ab][0-9a-f]{3}-[0-9a-f]{12}$/;

test("idempotency keys are version-4 UUIDs, also without crypto.randomUUID", async () => {
  const keys = new Set();
  for (let i = 0; i < 100; ++i) keys.add(await newIdempotencyKey());
  assert.equal(keys.size, 100);
  for (const key of keys) assert.match(key, UUID_V4);
  // A plain-http page: crypto has getRandomValues but no randomUUID.
  const real = Object.getOwnPropertyDescriptor(globalThis, "crypto");
  const { webcrypto } = await import("node:crypto");
  Object.defineProperty(globalThis, "crypto", { value: { getRandomValues: (a) => webcrypto.getRandomValues(a) }, configurable: true });
  try {
    assert.match(await newIdempotencyKey(), UUID_V4);
  } finally {
    if (real) Object.defineProperty(globalThis, "crypto", real);
    else delete globalThis.crypto;
  }
});

test("arrays with parameters, and an idempotent retry", { skip }, async () => {
  const client = new FlatcutClient(url);
  const { vertices, faces } = curvedPatch();
  const key = await newIdempotencyKey();
  const job = await client.submitArrays(vertices, faces, { strategy: "curvature", units: "cm" }, { idempotencyKey: key });
  const again = await client.submitArrays(vertices, faces, { strategy: "curvature", units: "cm" }, { idempotencyKey: key });
  assert.equal(again.id, job.id);
  await client.wait(job.id, { signal: AbortSignal.timeout(60_000) });
  const result = await client.result(job.id);
  assert.equal(result.pattern.units, "cm");
  assert.equal(result.pattern.faces.length, faces.length);
  assert.ok(result.metrics.area_distortion < 0.05);
});

test("errors carry the service's code and detail", { skip }, async () => {
  const client = new FlatcutClient(url);
  await assert.rejects(client.submitArrays([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 5]]), (error) => {
    assert.ok(error instanceof FlatcutError);
    assert.equal(error.status, 422);
    assert.equal(error.code, "invalid-mesh");
    assert.match(error.detail, /face 0/);
    return true;
  });
  await assert.rejects(client.submitFile(cow, "obj", { strategy: "sideways" }), { code: "invalid-parameter" });
  await assert.rejects(client.status("no-such-job"), { status: 404, code: "job-not-found" });
  await assert.rejects(new FlatcutClient("http://127.0.0.1:9", { retries: 0 }).status("x"), { status: 0, code: "unreachable" });
});

// Every job the daemon starts meanwhile waits running (with_server.py's FLATCUT_TEST_HOLD_FILE), so that
// a test does not depend on how long a job takes.
async function withJobsHeld(body) {
  await writeFile(process.env.FLATCUT_TEST_HOLD_FILE, "held\n");
  try {
    return await body();
  } finally {
    await rm(process.env.FLATCUT_TEST_HOLD_FILE, { force: true });
  }
}

async function waitUntilHeld(client, id) {
  for (let i = 0; i < 3000; ++i) {
    const status = await client.status(id);
    if (status.state === "running" && status.stage === "held") return;
    await new Promise((resolve) => setTimeout(resolve, 20));
  }
  throw new Error(`job ${id} was not held running within 60 s`);
}

test("cancel a queued job, list it, and abort a wait", { skip }, async () => {
  const client = new FlatcutClient(url);
  const { vertices, faces } = curvedPatch();
  const [running, queued] = await withJobsHeld(async () => {
    const running = await client.submitArrays(vertices, faces);
    const queued = await client.submitArrays(vertices, faces, { units: "cm" }); // one worker: it waits behind the first
    await waitUntilHeld(client, running.id);
    assert.equal((await client.cancel(queued.id)).state, "cancelled");
    await assert.rejects(client.wait(queued.id), (error) => error instanceof JobFailed && error.job.state === "cancelled");
    const cancelled = [];
    for await (const job of client.jobs({ state: "cancelled" })) cancelled.push(job.id);
    assert.ok(cancelled.includes(queued.id));
    await assert.rejects(client.wait(running.id, { signal: AbortSignal.timeout(10) }), { name: "TimeoutError" });
    return [running, queued];
  });
  assert.equal((await client.wait(running.id, { signal: AbortSignal.timeout(120_000) })).state, "succeeded");
  await assert.rejects(client.result(queued.id), { status: 409 });
});

// The first POST is answered as a full queue (429) or a draining service (503) would answer it, with
// Retry-After 1; the retry goes to the real service.
for (const [status, code] of [[429, "queue-full"], [503, "shutting-down"]]) {
  test(`a submission refused with ${status} is retried with the same key`, { skip }, async () => {
    const keys = [];
    const refusingOnce = async (target, init) => {
      if (init.method !== "POST") return fetch(target, init);
      keys.push(init.headers["Idempotency-Key"]);
      if (keys.length > 1) return fetch(target, init);
      const problem = { type: `https://flatcut.dev/problems/${code}`, title: code, status, code, detail: "refused once" };
      return new Response(JSON.stringify(problem), { status, headers: { "Content-Type": "application/problem+json", "Retry-After": "1" } });
    };
    const client = new FlatcutClient(url, { fetch: refusingOnce });
    const { vertices, faces } = curvedPatch();
    const started = Date.now();
    const job = await client.submitArrays(vertices, faces);
    assert.ok(Date.now() - started >= 1000, "the retry waited out Retry-After");
    assert.equal(keys.length, 2);
    assert.equal(keys[0], keys[1]);
    assert.equal((await client.wait(job.id, { signal: AbortSignal.timeout(60_000) })).state, "succeeded");
    const lastRefusal = new FlatcutClient(url, { retries: 0, fetch: refusingOnce });
    keys.length = 0;
    await assert.rejects(lastRefusal.submitArrays(vertices, faces), { status, code });
  });
}

test("synchronous flatten", { skip }, async () => {
  const client = new FlatcutClient(url);
  const { vertices, faces } = curvedPatch(4);
  const obj = vertices.map((v) => `v ${v.join(" ")}\n`).join("") + faces.map((f) => `f ${f.map((i) => i + 1).join(" ")}\n`).join("");
  const result = await client.flattenFile(obj, "obj");
  assert.equal(result.pattern.faces.length, faces.length);
  assert.match(await client.flattenFile(obj, "obj", {}, { as: "svg" }), /<svg/);
});

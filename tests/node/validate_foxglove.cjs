// Reads an `agdds_mcap_info --foxglove` file as Foxglove would: with @mcap/core (an MCAP reader
// independent of ours; zstd chunks through @foxglove/wasm-zstd), and checks
//  - every channel is JSON with a jsonschema schema named after a Foxglove well-known type;
//  - the schema embedded in the file agrees with the published one of @foxglove/schemas: every
//    property it declares exists there with the same type and content encoding, and it declares
//    every property the published schema requires (recursively);
//  - every message parses as JSON and validates against the published schema (ajv);
//  - base64 fields decode, and images hold step * height bytes, point clouds a whole number of points.
// Usage: node validate_foxglove.cjs FILE.mcap [EXPECTED_TOPIC=COUNT ...]
// Prints one line per topic and "ok: N messages"; exits 1 with the reasons otherwise.
"use strict";
const fs = require("node:fs/promises");
const { McapIndexedReader } = require("@mcap/core");
const Ajv = require("ajv");
const published = require("@foxglove/schemas/jsonschema");
const zstd = require("@foxglove/wasm-zstd");

const problems = [];
const fail = (why) => problems.push(why);

// Published schema properties are either {type} or, for enums, {oneOf: [{const}]}.
function kindOf(s) {
  if (!s) return undefined;
  if (s.type) return s.type;
  if (s.oneOf || s.enum) return "integer";
  return undefined;
}

function compareSchemas(ours, theirs, path) {
  if (kindOf(ours) !== kindOf(theirs)) fail(`${path}: type ${kindOf(ours)} here, ${kindOf(theirs)} published`);
  if ((ours.contentEncoding || "") !== (theirs.contentEncoding || ""))
    fail(`${path}: contentEncoding '${ours.contentEncoding || ""}' here, '${theirs.contentEncoding || ""}' published`);
  if (kindOf(theirs) === "object" && theirs.properties) {
    const mine = ours.properties || {};
    for (const name of Object.keys(mine)) {
      if (!(name in theirs.properties)) fail(`${path}.${name}: not a property of the published schema`);
      else compareSchemas(mine[name], theirs.properties[name], `${path}.${name}`);
    }
    for (const name of theirs.required || [])
      if (!(name in mine)) fail(`${path}.${name}: required by the published schema, not declared here`);
  }
  if (kindOf(theirs) === "array" && ours.items && theirs.items) compareSchemas(ours.items, theirs.items, `${path}[]`);
}

async function main() {
  const [file, ...expected] = process.argv.slice(2);
  if (!file) throw new Error("usage: node validate_foxglove.cjs FILE.mcap [TOPIC=COUNT ...]");
  await zstd.isLoaded;
  const handle = await fs.open(file, "r");
  const readable = {
    size: async () => BigInt((await handle.stat()).size),
    read: async (offset, length) => {
      const buf = Buffer.alloc(Number(length));
      await handle.read(buf, 0, Number(length), Number(offset));
      return new Uint8Array(buf.buffer, buf.byteOffset, buf.length);
    },
  };
  const reader = await McapIndexedReader.Initialize({
    readable,
    decompressHandlers: { zstd: (data, size) => zstd.decompress(data, Number(size)) },
  });
  const ajv = new Ajv({ strict: false, allErrors: true });
  const validators = new Map();
  for (const [id, channel] of reader.channelsById) {
    const schema = reader.schemasById.get(channel.schemaId);
    const where = `channel ${channel.topic}`;
    if (channel.messageEncoding !== "json") fail(`${where}: message encoding ${channel.messageEncoding}, not json`);
    if (!schema) { fail(`${where}: no schema`); continue; }
    if (schema.encoding !== "jsonschema") fail(`${where}: schema encoding ${schema.encoding}`);
    const type = schema.name.replace(/^foxglove\./, "");
    const theirs = published[type];
    if (!schema.name.startsWith("foxglove.") || !theirs) { fail(`${where}: ${schema.name} is not a Foxglove well-known type`); continue; }
    let ours;
    try { ours = JSON.parse(new TextDecoder().decode(schema.data)); } catch (e) { fail(`${where}: schema is not JSON: ${e}`); continue; }
    if (ours.title !== schema.name) fail(`${where}: schema title ${ours.title}, name ${schema.name}`);
    compareSchemas(ours, theirs, schema.name);
    validators.set(id, { validate: ajv.compile(theirs), type, topic: channel.topic });
  }
  const counts = new Map();
  let total = 0;
  for await (const m of reader.readMessages()) {
    const v = validators.get(m.channelId);
    if (!v) continue;
    const where = `${v.topic} #${m.sequence}`;
    counts.set(v.topic, (counts.get(v.topic) || 0) + 1);
    ++total;
    let msg;
    try { msg = JSON.parse(new TextDecoder().decode(m.data)); } catch (e) { fail(`${where}: not JSON: ${e}`); continue; }
    if (!v.validate(msg)) { fail(`${where}: ${ajv.errorsText(v.validate.errors)}`); continue; }
    if (v.type === "RawImage") {
      const bytes = Buffer.from(msg.data, "base64");
      if (bytes.length !== msg.step * msg.height) fail(`${where}: ${bytes.length} bytes, step * height = ${msg.step * msg.height}`);
    }
    if (v.type === "PointCloud") {
      const bytes = Buffer.from(msg.data, "base64");
      if (msg.point_stride <= 0 || bytes.length % msg.point_stride !== 0) fail(`${where}: ${bytes.length} bytes, stride ${msg.point_stride}`);
      for (const f of msg.fields) if (f.offset >= msg.point_stride) fail(`${where}: field ${f.name} beyond the stride`);
    }
  }
  for (const [topic, n] of [...counts].sort()) console.log(`${topic}: ${n}`);
  for (const e of expected) {
    const [topic, n] = e.split("=");
    if ((counts.get(topic) || 0) !== Number(n)) fail(`${topic}: ${counts.get(topic) || 0} messages, expected ${n}`);
  }
  await handle.close();
  if (problems.length) {
    for (const p of problems.slice(0, 40)) console.error(`problem: ${p}`);
    console.error(`${problems.length} problem(s)`);
    process.exit(1);
  }
  console.log(`ok: ${total} messages`);
}

main().catch((e) => { console.error(`validate_foxglove.cjs: ${e.stack || e}`); process.exit(1); });

<?xml version="1.0" encoding="UTF-8"?>
<!--
  ActiveGrasp-DDS QoS classes, loaded by every binary whatever participant profile it uses
  (compiled in from this file). Each class is a pair of profiles "<class>.writer" / "<class>.reader";
  common/dds/include/agdds/dds/topics.hpp says which class each topic uses. Resource limits are set
  everywhere so that no history preallocates Fast DDS's default 5000 samples.
  Data-sharing is off in the request, reply, state and status classes: Fast DDS turns it on by
  itself for bounded types on one host, and a volatile data-sharing reader that matches a writer
  after the writer matched it counts what was already written as lost, with no repair
  (docs/architecture.md, QoS classes). Seen in CI: a client's first camera move written in that
  gap never reached arm_sim. Through the transports (shared memory, UDP) such samples are
  repaired. Events keep Fast DDS's default: there the other gap matters (a recorder's reader that
  matched before the writer matched it gets the samples from the pool; through the transports a
  volatile writer never sends them: a recorder lost two echoes so in CI).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <!-- Requests: reliable, volatile (a late server must not replay stale requests). KEEP_ALL with
         bounded resources: a writer waits (max_blocking_time) for a slow reader instead of
         overwriting samples it has not acknowledged, so nothing is lost silently. -->
    <data_writer profile_name="request.writer">
      <topic><historyQos><kind>KEEP_ALL</kind></historyQos><resourceLimitsQos><max_samples>16</max_samples><max_instances>1</max_instances><max_samples_per_instance>16</max_samples_per_instance><allocated_samples>4</allocated_samples></resourceLimitsQos></topic>
      <times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod></times>
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability><data_sharing><kind>OFF</kind></data_sharing></qos>
    </data_writer>
    <data_reader profile_name="request.reader">
      <topic><historyQos><kind>KEEP_ALL</kind></historyQos><resourceLimitsQos><max_samples>16</max_samples><max_instances>1</max_instances><max_samples_per_instance>16</max_samples_per_instance><allocated_samples>4</allocated_samples></resourceLimitsQos></topic>
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability><data_sharing><kind>OFF</kind></data_sharing></qos>
    </data_reader>

    <!-- Events (progress, results): reliable, volatile, KEEP_ALL, 64 deep. -->
    <data_writer profile_name="event.writer">
      <topic><historyQos><kind>KEEP_ALL</kind></historyQos><resourceLimitsQos><max_samples>64</max_samples><max_instances>1</max_instances><max_samples_per_instance>64</max_samples_per_instance><allocated_samples>4</allocated_samples></resourceLimitsQos></topic>
      <times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod></times>
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
    </data_writer>
    <data_reader profile_name="event.reader">
      <topic><historyQos><kind>KEEP_ALL</kind></historyQos><resourceLimitsQos><max_samples>64</max_samples><max_instances>1</max_instances><max_samples_per_instance>64</max_samples_per_instance><allocated_samples>4</allocated_samples></resourceLimitsQos></topic>
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
    </data_reader>

    <!-- Replies: reliable and TRANSIENT_LOCAL (last 16), so a reply is not lost when the server's
         writer matches the client's reader only after the client already saw the server (discovery
         is not symmetric in time; a volatile reply written in that gap never reaches the client).
         Clients keep only replies carrying their own client_id and a pending request_id. -->
    <data_writer profile_name="reply.writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos><resourceLimitsQos><max_samples>16</max_samples><max_instances>1</max_instances><max_samples_per_instance>16</max_samples_per_instance><allocated_samples>4</allocated_samples></resourceLimitsQos></topic>
      <times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod></times>
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>TRANSIENT_LOCAL</kind></durability><data_sharing><kind>OFF</kind></data_sharing></qos>
    </data_writer>
    <data_reader profile_name="reply.reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos><resourceLimitsQos><max_samples>16</max_samples><max_instances>1</max_instances><max_samples_per_instance>16</max_samples_per_instance><allocated_samples>4</allocated_samples></resourceLimitsQos></topic>
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>TRANSIENT_LOCAL</kind></durability><data_sharing><kind>OFF</kind></data_sharing></qos>
    </data_reader>

    <!-- Latest state (maps, Fisher): late joiners get the last sample. -->
    <data_writer profile_name="state.writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos><resourceLimitsQos><max_samples>1</max_samples><max_instances>1</max_instances><max_samples_per_instance>1</max_samples_per_instance><allocated_samples>1</allocated_samples></resourceLimitsQos></topic>
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>TRANSIENT_LOCAL</kind></durability><data_sharing><kind>OFF</kind></data_sharing></qos>
    </data_writer>
    <data_reader profile_name="state.reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos><resourceLimitsQos><max_samples>1</max_samples><max_instances>1</max_instances><max_samples_per_instance>1</max_samples_per_instance><allocated_samples>1</allocated_samples></resourceLimitsQos></topic>
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>TRANSIENT_LOCAL</kind></durability><data_sharing><kind>OFF</kind></data_sharing></qos>
    </data_reader>

    <!-- Service heartbeats: the last few per topic survive for late joiners (a monitor, a recorder). -->
    <data_writer profile_name="status.writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos><resourceLimitsQos><max_samples>4</max_samples><max_instances>1</max_instances><max_samples_per_instance>4</max_samples_per_instance><allocated_samples>4</allocated_samples></resourceLimitsQos></topic>
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>TRANSIENT_LOCAL</kind></durability><data_sharing><kind>OFF</kind></data_sharing></qos>
    </data_writer>
    <data_reader profile_name="status.reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos><resourceLimitsQos><max_samples>64</max_samples><max_instances>1</max_instances><max_samples_per_instance>64</max_samples_per_instance><allocated_samples>4</allocated_samples></resourceLimitsQos></topic>
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>TRANSIENT_LOCAL</kind></durability><data_sharing><kind>OFF</kind></data_sharing></qos>
    </data_reader>

    <!-- Large samples (RGB-D frames, benchmark payloads): data-sharing on one host, few samples
         allocated because each preallocated slot is the type's bound (about 10 MiB for a frame).
         Under overload (a writer faster than its reader) a data-sharing writer reuses pool slots
         the reader has not taken yet, and Fast DDS 2.9 does so with KEEP_ALL too; frames are one per
         camera move, far below that rate (docs/benchmarks.md has the measurements). -->
    <data_writer profile_name="large.writer">
      <!-- 32 samples: a reader that falls behind (the recorder opening its file fell 20 samples
           behind a 2 MiB writer at 80 Hz) repairs from this history; with 4 it lost them.
           Memory: slots are allocated as they fill, so up to 32 samples (64 MiB at 2 MiB) while a
           reader is that far behind; a volatile writer drops what every reader has acknowledged. -->
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>32</max_samples><max_instances>1</max_instances>
          <max_samples_per_instance>32</max_samples_per_instance><allocated_samples>1</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod></times>
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>1</sec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>AUTOMATIC</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="large.reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>4</max_samples><max_instances>1</max_instances>
          <max_samples_per_instance>4</max_samples_per_instance><allocated_samples>1</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>AUTOMATIC</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>

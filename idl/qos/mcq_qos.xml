<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Every QoS of the MCQ system, chosen in code by profile name only
  (see idl/topics.md and docs/interfaces.md). Loaded explicitly by each
  process (Fast DDS 2.9 does not read it unless told).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <!-- UDPv4 between every pair of processes, on one host or several. No
           shared memory, neither as a transport nor as data sharing (OFF in
           every endpoint profile below): Fast DDS 2.9's shared-memory listener
           retries forever a message whose sender's segment is already gone
           ("Error receiving data: No such file or directory"), and that
           participant stays deaf to discovery from then on. Default 212 KB socket buffers drop most
           best-effort scans: 4 MiB (capped by net.core.rmem_max/wmem_max). -->
      <transport_descriptor>
        <transport_id>mcq_udp</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
      <!-- The same, bound to the loopback interface only (MCQ_DDS_HOST_ONLY=1). -->
      <transport_descriptor>
        <transport_id>mcq_udp_lo</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="mcq.participant" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>mcq_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- MCQ_DDS_HOST_ONLY=1 (a campaign's Slurm tasks): loopback only, so
         discovery and data never leave the host and runs on other hosts that
         picked the same domain id are never heard. -->
    <participant profile_name="mcq.participant.host_only">
      <rtps>
        <userTransports>
          <transport_id>mcq_udp_lo</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- MCQ_DDS_UDP_ONLY=1 (the ground processes of a run with link
         conditions, in their own network namespace): UDPv4 only, whatever
         mcq.participant holds, so that everything they exchange crosses the
         emulated link (docs/ground-link.md). -->
    <participant profile_name="mcq.participant.udp_only">
      <rtps>
        <userTransports>
          <transport_id>mcq_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- Lockstep handshake and control streams: nothing may be lost, the
         simulator waits for each command. Deadline: a stalled peer is noticed. -->
    <data_writer profile_name="mcq.control">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>1</sec></period></deadline>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="mcq.control">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>1</sec></period></deadline>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
    </data_reader>

    <!-- IMU samples, one per control step: reliable (lockstep waits for each
         step's sample) and a deeper history than mcq.control, because dead
         reckoning integrates every sample, not only the newest: 32 samples
         (160 ms at 200 Hz) cover a paced flight loop's longest wait. -->
    <data_writer profile_name="mcq.imu">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>1</sec></period></deadline>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="mcq.imu">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>1</sec></period></deadline>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos></topic>
    </data_reader>

    <!-- Lidar scans in real time: best effort, newest wins. -->
    <data_writer profile_name="mcq.scan">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>2</depth></historyQos></topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="mcq.scan">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>2</depth></historyQos></topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- Lidar scans in lockstep: the flight stack waits for the scan the clock
         announces, so a lost scan would stall the run; reliable instead. -->
    <data_writer profile_name="mcq.scan.lockstep">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>2</depth></historyQos></topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="mcq.scan.lockstep">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>2</depth></historyQos></topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- Plans and their acks: a late joiner gets the last one. -->
    <data_writer profile_name="mcq.latched">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="mcq.latched">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_reader>

    <!-- Mission status (2 Hz): latched, and a 2 s deadline so the ground
         notices a lost link. The recorder keeps every row: a lockstep run
         publishes many statuses a wall second, so the reader holds 256 (two
         minutes of mission) until they are taken, and the writer keeps 16 for
         repairs and for a reader that joins late. -->
    <data_writer profile_name="mcq.status">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>2</sec></period></deadline>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="mcq.status">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>2</sec></period></deadline>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos></topic>
    </data_reader>

    <!-- Commands, acks and map transfer: reliable, nothing dropped, and
         volatile: a flight stack that restarts must not replay old commands. -->
    <data_writer profile_name="mcq.command">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="mcq.command">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos></topic>
    </data_reader>

    <!-- Replies (command acks, map chunks): reliable and transient-local on
         both ends, so a reply written before discovery has matched the
         asker's reader is still delivered (askers filter by id and issuer). -->
    <data_writer profile_name="mcq.reply">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="mcq.reply">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos></topic>
    </data_reader>

    <!-- Events: reliable and transient-local with a history, so a recorder
         that joins late still gets the recent ones. -->
    <data_writer profile_name="mcq.event">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="mcq.event">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos></topic>
    </data_reader>

    <!-- Battery telemetry (10 Hz): reliable and kept, like status: the
         recorder must have every sample, in a lockstep run that outpaces it
         too (256 held at the reader), and a reader that joins late (the
         recorder) gets the last 32 (3.2 s), so a run's first sample is
         recorded however discovery went. -->
    <data_writer profile_name="mcq.telemetry">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="mcq.telemetry">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos></topic>
    </data_reader>
    <!-- The live view's copies of the exploration step (frontiers, path,
         coarse map; 1 Hz of mission time): the newest only, latched so a view
         that starts late draws at once, reliable so the large map message is
         not lost to one dropped fragment; a slow view never holds the flight
         up (keep last 1). Samples up to 3 MB: memory grows as needed. -->
    <data_writer profile_name="mcq.view">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="mcq.view">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <!-- The live view's readers of the 200 Hz state and the scans: best
         effort and newest only, so a view that is slow (or a browser on the
         far end of it) never makes a writer wait or repair. Reader only:
         the writers keep their own profiles. -->
    <data_writer profile_name="mcq.view.sample">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="mcq.view.sample">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>

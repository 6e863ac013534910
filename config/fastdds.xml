<?xml version="1.0" encoding="UTF-8"?>
<!-- Fast DDS transports for the guidance graph: shared memory with segments large enough for a
     1280x960 bgr8 image (3.7 MB) several times over, so images never fall back to fragmented UDP
     (which loses fragments on a busy machine and resends them only after a heartbeat), and UDPv4
     for discovery and for peers on other hosts. Loaded through FASTRTPS_DEFAULT_PROFILES_FILE. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>guidance_shm</transport_id>
        <type>SHM</type>
        <segment_size>33554432</segment_size>
        <maxMessageSize>16777216</maxMessageSize>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>guidance_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="guidance_participant" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>guidance_shm</transport_id>
          <transport_id>guidance_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>

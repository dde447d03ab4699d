<?xml version="1.0" encoding="UTF-8"?>
<!-- SPDX-License-Identifier: Apache-2.0
     Pins Cyclone DDS to loopback with unicast discovery (the ROS 2
     "localhost" settings). Use it through scripts/netns.sh, which also runs
     the program in a private network namespace. -->
<CycloneDDS><Domain Id="any">
  <General><Interfaces><NetworkInterface name="lo"/></Interfaces><AllowMulticast>false</AllowMulticast></General>
  <Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>
    <Peers><Peer address="127.0.0.1"/></Peers></Discovery>
  <!-- Ask for a 4 MB socket receive buffer (as much as the kernel allows
       below that): a burst of small samples then waits in the socket while
       the receive thread is not scheduled, instead of being dropped. -->
  <Internal><SocketReceiveBufferSize max="4MB"/></Internal>
</Domain></CycloneDDS>

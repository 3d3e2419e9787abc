# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Launch the aeroassist_ros node graph for a scenario, recorded to an MCAP bag.

``ros2 launch aeroassist_ros aeroassist.launch.py scenario:=case1 bag:=case1_bag``

Starts the recorder, ``trajectory_planner``, ``inverse_simulation`` and ``dynamics`` (the same
processes as ``aeroassist run``, which starts and supervises them itself where ROS 2 launch is
not installed). Each node gets ``config/nodes/<node>.yaml``, then ``config/graph/<scenario>.yaml``
when it exists, then the launch arguments. The nodes find each other in any start order (their
inputs are transient local, their waits have timeouts); when ``dynamics`` ends the run, the
launch shuts down, which stops the others with SIGINT: the recorder closes the bag.

Arguments: ``scenario`` (name or YAML path), ``overrides`` (``KEY=VALUE`` items separated by
spaces, the ``--set`` of ``aeroassist run`` for scenario keys), ``bag`` (bag directory to
create), ``real_time_factor`` (0: as fast as possible), ``namespace`` (the whole graph in
this namespace: every node, its topics, and ``/clock`` remapped to ``<namespace>/clock``, so
that two graphs run side by side in one domain; the recorder resolves its topics there too),
``use_sim_time`` (of the planner and the inverse simulation, default true: they follow the
dynamics node's ``/clock``; the dynamics node owns sim time and never uses it).
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, EmitEvent, OpaqueFunction, \
    SetEnvironmentVariable
from launch.events import Shutdown
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

PACKAGE = 'aeroassist_ros'


def _graph(context, *args, **kwargs):
    """Build the four node actions once the arguments are known."""
    from aeroassist_ros.ros.contract import recorded_topics
    from aeroassist_ros.ros.graph.run import namespace_arguments, normalize_namespace

    share = get_package_share_directory(PACKAGE)
    scenario = LaunchConfiguration('scenario').perform(context)
    overrides = LaunchConfiguration('overrides').perform(context).split()
    bag = LaunchConfiguration('bag').perform(context)
    real_time_factor = float(LaunchConfiguration('real_time_factor').perform(context))
    namespace = normalize_namespace(LaunchConfiguration('namespace').perform(context))
    use_sim_time = LaunchConfiguration('use_sim_time').perform(context).lower() in (
        'true', '1', 'yes')
    # __ns and the /clock remapping, given to every node as --ros-args (see the docstring).
    ros_arguments = namespace_arguments(namespace)
    graph_file = os.path.join(share, 'config', 'graph', f'{scenario}.yaml')

    def parameters(node, **values):
        files = [os.path.join(share, 'config', 'nodes', f'{node}.yaml')]
        if os.path.isfile(graph_file):
            files.append(graph_file)
        scenario_values = {'scenario': scenario}
        if overrides:
            scenario_values['overrides'] = overrides
        return [*files, {**scenario_values, **values}] if node != 'recorder' else files

    return [
        Node(package=PACKAGE, executable='recorder', name='recorder', output='screen',
             arguments=['-o', bag, *recorded_topics(namespace), '--from-copies', '--custom',
                        f'scenario={scenario}'],
             ros_arguments=ros_arguments, parameters=parameters('recorder')),
        Node(package=PACKAGE, executable='trajectory_planner', name='trajectory_planner',
             output='screen', ros_arguments=ros_arguments,
             parameters=parameters('trajectory_planner', use_sim_time=use_sim_time)),
        Node(package=PACKAGE, executable='inverse_simulation', name='inverse_simulation',
             output='screen', ros_arguments=ros_arguments,
             parameters=parameters('inverse_simulation', use_sim_time=use_sim_time)),
        Node(package=PACKAGE, executable='dynamics', name='dynamics', output='screen',
             ros_arguments=ros_arguments, parameters=parameters('dynamics', **{
                 'lockstep.real_time_factor': real_time_factor}),
             on_exit=[EmitEvent(event=Shutdown(reason='the dynamics node ended the run'))]),
    ]


def generate_launch_description():
    """Return the launch description of the graph (see the module docstring)."""
    share = get_package_share_directory(PACKAGE)
    actions = [
        DeclareLaunchArgument('scenario', default_value='case3_nominal',
                              description='Scenario: a name in config/scenarios or a YAML path'),
        DeclareLaunchArgument('overrides', default_value='',
                              description='Scenario overrides KEY=VALUE, separated by spaces'),
        DeclareLaunchArgument('bag', default_value='bag',
                              description='Bag directory to create (rosbag2 layout, MCAP)'),
        DeclareLaunchArgument('real_time_factor', default_value='0.0',
                              description='Sim seconds per wall second (0: as fast as possible)'),
        DeclareLaunchArgument('namespace', default_value='',
                              description='Namespace of the whole graph, /clock included '
                              '(empty: the root)'),
        DeclareLaunchArgument('use_sim_time', default_value='true',
                              description='use_sim_time of the planner and the inverse '
                              'simulation (the dynamics node owns /clock)'),
    ]
    if not (os.environ.get('FASTDDS_DEFAULT_PROFILES_FILE')
            or os.environ.get('FASTRTPS_DEFAULT_PROFILES_FILE')):
        # Fast discovery, a 5 s lease and 50 ms heartbeats (see the file).
        actions.append(SetEnvironmentVariable('FASTDDS_DEFAULT_PROFILES_FILE',
                                              os.path.join(share, 'config', 'fastdds.xml')))
    actions.append(OpaqueFunction(function=_graph))
    return LaunchDescription(actions)

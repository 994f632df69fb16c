from glob import glob

from setuptools import find_packages
from setuptools import setup

package_name = 'sdof_ros'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/launch', glob('launch/*.launch.py')),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
        ('share/' + package_name + '/config/models', glob('config/models/*.yaml')),
        ('share/' + package_name + '/config/tables', glob('config/tables/*.csv')),
        ('share/' + package_name + '/urdf', glob('urdf/*.urdf')),
        ('share/' + package_name + '/rviz', glob('rviz/*.rviz')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='sdof_ros authors',
    maintainer_email='sdof-ros@example.com',
    description='A virtual single-degree-of-freedom oscillator: exact equivalent-model '
                'simulation with damping-regime and stability diagnostics.',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'oscillator = sdof_ros.entry_points:oscillator',
            'diagnostics = sdof_ros.entry_points:diagnostics',
            'bringup = sdof_ros.entry_points:bringup',
            'describe = sdof_ros.entry_points:describe',
            'simulate = sdof_ros.entry_points:simulate',
            'analyze = sdof_ros.entry_points:analyze',
            'viewer = sdof_ros.entry_points:viewer',
            'oscillator_group = sdof_ros.entry_points:oscillator_group',
        ],
    },
)

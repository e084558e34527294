import glob

from setuptools import find_packages, setup

package_name = "drivetrain_bringup"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        ("share/" + package_name + "/launch", glob.glob("launch/*.launch.py")),
        ("share/" + package_name + "/config", glob.glob("config/*.yaml")),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="drivetrain-twin maintainers",
    maintainer_email="maintainers@drivetrain-twin.dev",
    description="Shared ROS adapters of drivetrain-twin, the launch file and the bag tools.",
    license="Apache-2.0",
    entry_points={"console_scripts": ["recorder = drivetrain_bringup.recorder:main",
                                      "player = drivetrain_bringup.player:main"]},
)

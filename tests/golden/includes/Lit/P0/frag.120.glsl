#version 120

uniform vec4 Globals[11];
varying vec2 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;

void main()
{
    gl_FragData[0] = (Globals[9] * clamp(dot(normalize(v_TEXCOORD1), -Globals[8].xyz), 0.0, 1.0)) * vec4(v_TEXCOORD0, 1.0, 1.0);
}

